#pragma once
// Pty: a real pseudo-terminal pair (posix_openpt, grantpt, unlockpt, ptsname), raw mode.
// The simulated device owns the master side; drivers open slave_path() (/dev/pts/N)
// through the real serial driver. The Pty also keeps one slave descriptor open so the
// line settings persist and the master does not see hang-ups while a driver reconnects.
// link() publishes the slave under a stable path (a symlink), which a "device that comes
// back" re-points to its new pty, like udev's /dev/serial/by-id links.
#include <string>

#include "hal/device/device_error.hpp"

namespace hal::serial::sim {

using device::DeviceError;

class Pty {
 public:
  static core::Result<Pty, DeviceError> open();
  Pty() = default;
  Pty(Pty&& o) noexcept;
  Pty& operator=(Pty&& o) noexcept;
  ~Pty();

  int master_fd() const { return master_; }
  const std::string& slave_path() const { return slave_path_; }
  bool valid() const { return master_ >= 0; }
  // Atomically (re)points the symlink `path` at the slave.
  core::Status<DeviceError> link(const std::string& path) const;
  void close();

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string slave_path_;
};

}  // namespace hal::serial::sim
