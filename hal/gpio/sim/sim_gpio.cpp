#include "hal/gpio/sim/sim_gpio.hpp"

#include <algorithm>

#include "core/common/strings.hpp"

namespace hal::gpio::sim {

SimGpioChip::SimGpioChip(std::vector<std::string> line_names, std::string name)
    : name_(std::move(name)), names_(std::move(line_names)), levels_(names_.size(), false) {}

core::Result<SimGpioLine, DeviceError> SimGpioChip::line(const std::string& name, gpio::Direction d) {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it == names_.end())
    return core::fail(DeviceError::NotFound,
                      core::strprintf("GPIO line \"%s\" not found on chip \"%s\"", name.c_str(), name_.c_str()));
  return SimGpioLine(*this, static_cast<size_t>(it - names_.begin()), d);
}

bool SimGpioChip::level(const std::string& name) const {
  std::lock_guard lock(mu_);
  const auto it = std::find(names_.begin(), names_.end(), name);
  return it != names_.end() && levels_[static_cast<size_t>(it - names_.begin())];
}

void SimGpioChip::drive(const std::string& name, bool v) {
  std::lock_guard lock(mu_);
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it != names_.end()) levels_[static_cast<size_t>(it - names_.begin())] = v;
}

core::Status<DeviceError> SimGpioLine::set(bool value) {
  if (direction_ != gpio::Direction::Output)
    return core::fail(DeviceError::BadConfig, core::strprintf("GPIO %s/%s: set on an input line", chip_->name_.c_str(),
                                                              chip_->names_[index_].c_str()));
  std::lock_guard lock(chip_->mu_);
  chip_->levels_[index_] = value;
  return {};
}

core::Result<bool, DeviceError> SimGpioLine::get() {
  std::lock_guard lock(chip_->mu_);
  return static_cast<bool>(chip_->levels_[index_]);
}

}  // namespace hal::gpio::sim
