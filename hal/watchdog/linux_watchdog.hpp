#pragma once
// LinuxWatchdog: Watchdog on the kernel's watchdog device (/dev/watchdog: bcm2835_wdt on the
// Raspberry Pi 4, omap_wdt on the BeagleBone). start() opens the device (which arms it),
// sets the timeout with WDIOC_SETTIMEOUT and reads the one in effect back with
// WDIOC_GETTIMEOUT; kick() writes one byte ('k', any byte but 'V' is a keep-alive); stop()
// writes the magic 'V' and closes, so an orderly exit does not reboot the board (unless the
// kernel has nowayout). A device without the ioctls (ENOTTY: a regular file or FIFO standing
// in for it in tests) keeps the requested timeout and the byte protocol. Destroying it
// without stop() closes without the 'V': the watchdog stays armed.
#include <string>

#include "hal/watchdog/watchdog.hpp"

namespace hal::watchdog {

class LinuxWatchdog final : public Watchdog {
 public:
  explicit LinuxWatchdog(std::string path) : path_(std::move(path)) {}
  LinuxWatchdog(const LinuxWatchdog&) = delete;
  LinuxWatchdog& operator=(const LinuxWatchdog&) = delete;
  ~LinuxWatchdog() override;

  core::Status<DeviceError> start(std::chrono::seconds timeout) override;
  core::Status<DeviceError> kick() override;
  core::Status<DeviceError> stop() override;
  std::chrono::seconds timeout() const override { return timeout_; }
  const std::string& path() const { return path_; }

 private:
  core::Status<DeviceError> write_byte(char c, const char* what);
  std::string path_;
  int fd_ = -1;
  std::chrono::seconds timeout_{0};
};

}  // namespace hal::watchdog
