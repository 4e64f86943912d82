#pragma once
// Watchdog: a hardware watchdog that resets the board unless it is kicked in time. start()
// arms it with a timeout, kick() is the keep-alive, stop() disarms it on an orderly exit
// (a crash or a hang leaves it armed, so the board reboots). Errors name the device.
#include <chrono>

#include "hal/device/device_error.hpp"

namespace hal::watchdog {

using device::DeviceError;

class Watchdog {
 public:
  virtual ~Watchdog() = default;
  virtual core::Status<DeviceError> start(std::chrono::seconds timeout) = 0;
  virtual core::Status<DeviceError> kick() = 0;
  virtual core::Status<DeviceError> stop() = 0;
  // The timeout in effect after start() (what the device reports; the requested one when
  // the device cannot tell).
  virtual std::chrono::seconds timeout() const = 0;
};

}  // namespace hal::watchdog
