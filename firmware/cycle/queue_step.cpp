#include "firmware/cycle/queue_step.hpp"

namespace firmware::cycle {

using console::ControlError;
using core::fail;

StepStatus QueueStep::run(StepContext& c) {
  const auto& r = c.last.record;
  if (!c.dev.uplink || r.id == 0) return {};
  const auto& summary = mapper_.summary(c);
  const auto& points = mapper_.points(c);
  if (auto st = c.dev.uplink->submit(summary, points, summary.time_s * 1000); !st)
    return fail(ControlError::Failed, st.message());
  if (c.last.reference && c.reference_id == r.id)
    if (auto st = reference_.submit_geometry(c, true); !st) return st;
  return {};
}

}  // namespace firmware::cycle
