#pragma once
// SimPowerLine: the sim board's instrument power relay. It drives the simulated GPIO line
// (so tests and the console see its level) and switches the simulated instrument with it:
// off closes the instrument's pty (the driver sees a hang-up), on brings it back.
#include "hal/gpio/sim/sim_gpio.hpp"
#include "hal/serial/sim/sim_serial_device.hpp"

namespace board::sim {

class SimPowerLine final : public hal::gpio::GpioLine {
 public:
  SimPowerLine(hal::gpio::sim::SimGpioLine line, hal::serial::sim::SimSerialDevice& device)
      : line_(std::move(line)), device_(device) {}
  core::Status<hal::device::DeviceError> set(bool value) override;
  core::Result<bool, hal::device::DeviceError> get() override { return line_.get(); }

 private:
  hal::gpio::sim::SimGpioLine line_;
  hal::serial::sim::SimSerialDevice& device_;
  bool on_ = true;  // the device runs after start()
};

}  // namespace board::sim
