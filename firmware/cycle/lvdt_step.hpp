#pragma once
// LvdtStep: the contact sensor. One reading with the sensor powered for it (sensor_power
// on, the configured warm-up, the reading, power off again; a board without the line
// reads at once). The appliance's own reading replaces the bundle's (never a number
// without a valid state) and goes into the stored epoch; a sensor without a probe or out
// of range is a warning, not a failed epoch. read_for_console() is the console's
// `lvdt read` (EpochCycle's adapter, CycleControl, checks that the cycle sleeps).
#include <optional>
#include <string>
#include <vector>

#include "firmware/cycle/step_context.hpp"

namespace firmware::cycle {

class LvdtStep {
 public:
  StepStatus run(StepContext& c);
  core::Result<std::vector<console::LvdtValue>, console::ControlError> read_for_console(StepContext& c);

 private:
  core::Result<hal::lvdt::Displacement, hal::lvdt::SensorError> read_powered(StepContext& c);
  std::optional<double> mm_;
  std::string state_;
};

}  // namespace firmware::cycle
