#pragma once
// PowerStep: the instrument's power. on(): GPIO instrument_power on and the settle time
// (off first, and settle, when the instrument stopped answering last time: a power
// cycle); off(): instrument, sensor power and status LED off (the power-down step, and
// after the console's device commands).
#include "firmware/cycle/step_context.hpp"

namespace firmware::cycle {

class PowerStep {
 public:
  StepStatus on(StepContext& c);
  StepStatus off(StepContext& c);
};

}  // namespace firmware::cycle
