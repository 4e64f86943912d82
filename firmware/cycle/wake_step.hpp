#pragma once
// WakeStep: the board's on_wake hook, the status LED on, the wake input read (an active
// input is an info event), and a warning when the epoch's time is before the previous
// epoch's (the wall clock was set back before start-up). Waits on nothing; EpochCycle
// checks its limit after it ran.
#include "firmware/cycle/step_context.hpp"

namespace firmware::cycle {

class WakeStep {
 public:
  StepStatus run(StepContext& c);
};

}  // namespace firmware::cycle
