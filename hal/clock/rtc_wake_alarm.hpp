#pragma once
// RtcWakeAlarm: the real-time clock's wake alarm through sysfs
// (/sys/class/rtc/rtc0/wakealarm: absolute Unix seconds, empty when no alarm is set; a new
// alarm over an active one is EBUSY, so set() writes 0 (clear) first, then the time, and
// reads it back: an RTC that did not take it (a time in the past, no alarm support) is an
// error, never a silent no-wake). The path is configurable, so tests use a temporary file.
// Errors are hal::device::DeviceError naming the path.
#include <cstdint>
#include <string>

#include "hal/device/device_error.hpp"

namespace hal::clock {

using device::DeviceError;

class RtcWakeAlarm {
 public:
  explicit RtcWakeAlarm(std::string path) : path_(std::move(path)) {}

  core::Status<DeviceError> set(std::int64_t unix_seconds);
  core::Status<DeviceError> clear();
  // The alarm time (Unix seconds), 0 when none is set.
  core::Result<std::int64_t, DeviceError> get() const;
  const std::string& path() const { return path_; }

 private:
  core::Status<DeviceError> write_value(std::int64_t v);
  std::string path_;
};

}  // namespace hal::clock
