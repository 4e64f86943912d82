#pragma once
// AlarmStep: an epoch with alarm candidates (ProcessStep) is re-measured once (image +
// scan, LVDT, processing again, through the StepRunner); the alarm needs both. A
// confirmed alarm switches the alarm output on; the record carries it, the queue sends it
// at once after the commit. The alarm path makes no allocation.
#include "firmware/cycle/step_context.hpp"
#include "firmware/cycle/step_runner.hpp"

namespace firmware::cycle {

class AlarmStep {
 public:
  StepStatus run(StepContext& c, StepRunner& steps);
};

}  // namespace firmware::cycle
