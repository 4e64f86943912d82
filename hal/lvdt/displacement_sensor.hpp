#pragma once
// DisplacementSensor: a contact displacement sensor (LVDT) read on demand. A reading is a
// number only when the sensor is fine: no probe and over-range are errors (states), never
// values. Messages name the device path.
#include <cstddef>
#include <string>

#include "core/common/result.hpp"

namespace hal::lvdt {

// Channels (sensors) one appliance reads per epoch: a fixed capacity, reserved at start-up.
inline constexpr size_t kMaxChannels = 8;

enum class SensorError {
  Timeout,          // no (complete) answer
  Disconnected,     // the port went away and could not be reopened in time
  Io,               // other port errors
  Protocol,         // garbage, bad CRC, wrong slave/function/length
  DeviceException,  // the device refused the request (Modbus exception)
  NoProbe,          // no probe connected / open coil
  OverRange,        // core outside the calibrated stroke
};

struct Displacement {
  double mm = 0;
};

class DisplacementSensor {
 public:
  virtual ~DisplacementSensor() = default;
  virtual core::Result<Displacement, SensorError> read() = 0;
  virtual const std::string& device() const = 0;
};

}  // namespace hal::lvdt
