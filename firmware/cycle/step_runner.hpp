#pragma once
// StepRunner: runs one step of the cycle as the state machine does (the between-steps
// hook, the watchdog, the trace mark, the limit). The alarm step re-measures through it.
#include "firmware/cycle/cycle_state.hpp"
#include "firmware/cycle/step_context.hpp"

namespace firmware::cycle {

class StepRunner {
 public:
  virtual StepStatus enter(CycleState s) = 0;

 protected:
  ~StepRunner() = default;
};

}  // namespace firmware::cycle
