#pragma once
// SimGpioChip: simulated GPIO lines for the host board ([gpio] chip = sim). Lines are
// named at start-up; line() hands out a GpioLine on one of them (unknown names are
// NotFound, naming chip and line, like the libgpiod driver). Tests and the simulator read
// outputs with level() and drive inputs with drive(). Thread-safe.
#include <mutex>
#include <string>
#include <vector>

#include "hal/gpio/gpiod_line.hpp"

namespace hal::gpio::sim {

using device::DeviceError;

class SimGpioChip;

class SimGpioLine final : public gpio::GpioLine {
 public:
  core::Status<DeviceError> set(bool value) override;
  core::Result<bool, DeviceError> get() override;

 private:
  friend class SimGpioChip;
  SimGpioLine(SimGpioChip& chip, size_t index, gpio::Direction d) : chip_(&chip), index_(index), direction_(d) {}
  SimGpioChip* chip_;
  size_t index_;
  gpio::Direction direction_;
};

class SimGpioChip {
 public:
  explicit SimGpioChip(std::vector<std::string> line_names, std::string name = "sim");
  core::Result<SimGpioLine, DeviceError> line(const std::string& name, gpio::Direction d);
  bool level(const std::string& name) const;   // false for unknown names
  void drive(const std::string& name, bool v);  // an input's level, set from outside

 private:
  friend class SimGpioLine;
  std::string name_;
  std::vector<std::string> names_;
  std::vector<bool> levels_;
  mutable std::mutex mu_;
};

}  // namespace hal::gpio::sim
