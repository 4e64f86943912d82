#include "firmware/cycle/power_step.hpp"

namespace firmware::cycle {

using console::ControlError;
using core::fail;

StepStatus PowerStep::on(StepContext& c) {
  auto& dev = c.dev;
  if (c.power_cycle_next) {
    c.event(storage::EventLevel::Info, "power on: power-cycling the instrument after it stopped answering");
    if (auto st = dev.instrument_power->set(false); !st) return fail(ControlError::Device, st.message());
    dev.step_clock->sleep_for(c.settings.power_settle);
    c.power_cycle_next = false;
  }
  if (auto st = dev.instrument_power->set(true); !st) return fail(ControlError::Device, st.message());
  dev.step_clock->sleep_for(c.settings.power_settle);
  return {};
}

StepStatus PowerStep::off(StepContext& c) {
  for (auto* line : {c.dev.instrument_power, c.dev.sensor_power, c.dev.status_led})
    if (line)
      if (auto st = line->set(false); !st) return fail(ControlError::Device, st.message());
  return {};
}

}  // namespace firmware::cycle
