#include "hal/clock/rtc_wake_alarm.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

#include "core/common/strings.hpp"

namespace hal::clock {

using core::fail;
using core::strprintf;

namespace {

std::string device_name(const std::string& path) { return "RTC wake alarm " + path; }

}  // namespace

core::Status<DeviceError> RtcWakeAlarm::write_value(std::int64_t v) {
  const int fd = ::open(path_.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) return device::errno_error(errno, device_name(path_), "open for writing");
  const std::string text = strprintf("%lld\n", (long long)v);
  const ssize_t n = ::write(fd, text.data(), text.size());
  const int err = errno;
  ::close(fd);
  if (n != ssize_t(text.size()))
    return device::errno_error(n < 0 ? err : EIO, device_name(path_), strprintf("write %lld", (long long)v).c_str());
  return {};
}

core::Status<DeviceError> RtcWakeAlarm::clear() { return write_value(0); }

core::Result<std::int64_t, DeviceError> RtcWakeAlarm::get() const {
  const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return device::errno_error(errno, device_name(path_), "open for reading");
  char buf[32];
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  const int err = errno;
  ::close(fd);
  if (n < 0) return device::errno_error(err, device_name(path_), "read");
  buf[n] = '\0';
  size_t len = size_t(n);
  while (len > 0 && (buf[len - 1] == '\n' || buf[len - 1] == ' ')) buf[--len] = '\0';
  if (len == 0) return std::int64_t(0);  // no alarm set
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(buf, &end, 10);
  if (*end != '\0' || errno != 0 || v < 0)
    return fail(DeviceError::Io, strprintf("%s: read \"%s\", not a time in seconds", device_name(path_).c_str(), buf));
  return std::int64_t(v);
}

core::Status<DeviceError> RtcWakeAlarm::set(std::int64_t unix_seconds) {
  if (unix_seconds <= 0)
    return fail(DeviceError::BadConfig, strprintf("%s: alarm time %lld is not a time", device_name(path_).c_str(),
                                                  (long long)unix_seconds));
  if (auto st = clear(); !st) return st;
  if (auto st = write_value(unix_seconds); !st) return st;
  auto back = get();
  if (!back) return back.error();
  if (*back != unix_seconds)
    return fail(DeviceError::Io, strprintf("%s: wrote %lld, read back %lld (a time in the past, or no alarm support)",
                                           device_name(path_).c_str(), (long long)unix_seconds, (long long)*back));
  return {};
}

}  // namespace hal::clock
