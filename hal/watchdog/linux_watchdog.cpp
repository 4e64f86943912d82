#include "hal/watchdog/linux_watchdog.hpp"

#include <fcntl.h>
#include <linux/watchdog.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>

#include "core/common/strings.hpp"

namespace hal::watchdog {

using core::fail;

LinuxWatchdog::~LinuxWatchdog() {
  if (fd_ >= 0) ::close(fd_);  // no magic 'V': a watchdog left running still resets the board
}

core::Status<DeviceError> LinuxWatchdog::start(std::chrono::seconds timeout) {
  if (fd_ >= 0) return fail(DeviceError::BadConfig, "watchdog " + path_ + ": already started");
  if (timeout.count() < 1 || timeout.count() > 65535)
    return fail(DeviceError::BadConfig, core::strprintf("watchdog %s: timeout %lld s out of range (1 .. 65535)",
                                                        path_.c_str(), (long long)timeout.count()));
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd_ < 0) return device::errno_error(errno, "watchdog " + path_, "open");
  int t = int(timeout.count());
  timeout_ = timeout;
  if (::ioctl(fd_, WDIOC_SETTIMEOUT, &t) != 0) {
    const int err = errno;
    // not a watchdog character device: the byte protocol only
    if (device::is_no_such_ioctl(err)) return {};
    // EINVAL: beyond the device's range (bcm2835_wdt: 15 s); EOPNOTSUPP: a fixed timeout
    if (err != EOPNOTSUPP) {
      auto e = device::errno_error(err, core::strprintf("watchdog %s", path_.c_str()),
                                   core::strprintf("WDIOC_SETTIMEOUT %d s", int(timeout.count())).c_str());
      (void)stop();  // disarm what the open armed
      return e;
    }
  }
  if (::ioctl(fd_, WDIOC_GETTIMEOUT, &t) == 0 && t > 0) timeout_ = std::chrono::seconds(t);
  return {};
}

core::Status<DeviceError> LinuxWatchdog::write_byte(char c, const char* what) {
  if (fd_ < 0) return fail(DeviceError::Closed, "watchdog " + path_ + ": " + what + ": not started");
  for (;;) {
    const ssize_t n = ::write(fd_, &c, 1);
    if (n == 1) return {};
    if (n < 0 && errno == EINTR) continue;
    return device::errno_error(n < 0 ? errno : EIO, "watchdog " + path_, what);
  }
}

core::Status<DeviceError> LinuxWatchdog::kick() { return write_byte('k', "keep-alive"); }

core::Status<DeviceError> LinuxWatchdog::stop() {
  if (fd_ < 0) return {};
  auto st = write_byte('V', "magic close");
  ::close(fd_);
  fd_ = -1;
  return st;
}

}  // namespace hal::watchdog
