#include "firmware/cycle/alarm_step.hpp"

#include <cstdio>

namespace firmware::cycle {

using console::ControlError;
using core::fail;
using storage::EventLevel;

StepStatus AlarmStep::run(StepContext& c, StepRunner& steps) {
  auto& e = c.last;
  if (!c.processed || !e.record.significant) return {};
  char msg[128];  // no allocation
  std::snprintf(msg, sizeof msg, "alarm: %d significant points beyond %.2f mm; re-measuring to confirm",
                e.significant, c.config.alarm_dh_limit_mm);
  c.event(EventLevel::Warn, msg);
  e.remeasured = true;
  for (CycleState s : {CycleState::Acquire, CycleState::ReadLvdt, CycleState::Process})
    if (auto st = steps.enter(s); !st) return st;
  c.state = CycleState::EvaluateAlarm;
  if (!e.record.significant) return {};
  e.record.alarm = true;
  std::snprintf(msg, sizeof msg, "alarm: confirmed, max |dh| %.2f mm", e.max_abs_dh_mm);
  c.event(EventLevel::Error, msg);
  if (c.dev.alarm_out)
    if (auto st = c.dev.alarm_out->set(true); !st) return fail(ControlError::Device, st.message());
  return {};
}

}  // namespace firmware::cycle
