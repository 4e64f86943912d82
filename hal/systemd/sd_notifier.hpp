#pragma once
// SdNotifier: the sd_notify protocol of a systemd Type=notify service, written directly on
// the datagram socket named by $NOTIFY_SOCKET (a path, or an abstract name when it starts
// with '@'), without libsystemd. READY=1 once started, STATUS=<text> for `systemctl
// status`, STOPPING=1 on an orderly exit, and, as a Watchdog, WATCHDOG=1 for each kick():
// systemd restarts the service when no kick arrives within WatchdogSec ($WATCHDOG_USEC;
// ignored when $WATCHDOG_PID names another process). It is kicked beside the hardware
// watchdog (hal::watchdog::WatchdogPair) by the cycle before every step and by the
// KickingClock in every wait (a quarter of the shorter timeout).
// Without $NOTIFY_SOCKET (not started by systemd) every call does nothing and succeeds.
// A message is built in a fixed buffer: nothing allocates after open(). A UNIX datagram
// queue holds about 10 messages; when it is full (systemd busy) a send waits up to
// kSendTimeoutMs, then fails. Errors name the socket.
#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

#include "hal/watchdog/watchdog.hpp"

namespace hal::systemd {

using device::DeviceError;

class SdNotifier final : public watchdog::Watchdog {
 public:
  static constexpr size_t kMaxMessage = 256;  // STATUS= texts are cut to fit
  static constexpr int kSendTimeoutMs = 1000;

  SdNotifier() = default;
  ~SdNotifier() override;
  SdNotifier(const SdNotifier&) = delete;
  SdNotifier& operator=(const SdNotifier&) = delete;

  // From the environment: NOTIFY_SOCKET, WATCHDOG_USEC, WATCHDOG_PID.
  core::Status<DeviceError> open_from_environment();
  // socket "" = disabled; watchdog_usec 0 = no service watchdog.
  core::Status<DeviceError> open(std::string socket, std::uint64_t watchdog_usec);

  bool enabled() const { return fd_ >= 0; }
  bool watchdog_enabled() const { return enabled() && watchdog_usec_ > 0; }
  const std::string& socket() const { return socket_; }

  core::Status<DeviceError> ready();
  core::Status<DeviceError> status(std::string_view text);
  // One datagram as it is ("READY=1\nSTATUS=..."); at most kMaxMessage bytes.
  core::Status<DeviceError> send(std::string_view message);

  // Watchdog: start() only checks that systemd's watchdog is set; kick() sends WATCHDOG=1
  // (nothing without WatchdogSec); stop() sends STOPPING=1.
  core::Status<DeviceError> start(std::chrono::seconds timeout) override;
  core::Status<DeviceError> kick() override;
  core::Status<DeviceError> stop() override;
  std::chrono::seconds timeout() const override;
  std::int64_t sent() const { return sent_; }

 private:
  std::string socket_;
  int fd_ = -1;
  std::uint64_t watchdog_usec_ = 0;
  std::int64_t sent_ = 0;
};

}  // namespace hal::systemd
