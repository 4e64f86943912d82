#pragma once
// LvdtStep: the contact sensors, every wired channel ([lvdt] channel, up to
// hal::lvdt::kMaxChannels). One reading per channel with the sensors powered once for them
// (sensor_power on, the configured warm-up, each channel's reading, power off again; a board
// without the line reads at once). The appliance's own readings replace the bundle's (never
// a number without a valid state) and go into the stored epoch (the epochs table keeps the
// first channel, StepContext::lvdt_mm every channel for the uplink); a channel without a probe, out of range
// or silent is a named warning and an empty value, not a failed epoch. read_for_console() is
// the console's `lvdt read` (EpochCycle's adapter, CycleControl, checks that the cycle sleeps).
#include <vector>

#include "firmware/cycle/step_context.hpp"

namespace firmware::cycle {

class LvdtStep {
 public:
  using Reading = core::Result<hal::lvdt::Displacement, hal::lvdt::SensorError>;

  StepStatus run(StepContext& c);
  core::Result<std::vector<console::LvdtValue>, console::ControlError> read_for_console(StepContext& c);

 private:
  // Every channel's reading, handed to each(i, reading); a failed power-on is every channel's error.
  template <class F>
  void read_powered(StepContext& c, F&& each);
};

}  // namespace firmware::cycle
