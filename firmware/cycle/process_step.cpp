#include "firmware/cycle/process_step.hpp"

#include <algorithm>
#include <cmath>

namespace firmware::cycle {

using console::ControlError;
using core::fail;

StepStatus ProcessStep::run(StepContext& c) {
  const auto in = c.input();
  const core::Deadline deadline = c.step_deadline(c.settings.process, true);  // progress, cancel
  const auto failed = [&c](const core::Status<core::pipeline::PipelineError>& st) {
    if (c.cancelled()) return fail(ControlError::Failed, StepContext::kCancelled);
    return fail(st.code() == core::pipeline::PipelineError::TimeLimit ? ControlError::Timeout : ControlError::Failed,
                st.message());
  };
  if (c.reference_id == 0) {
    if (auto st = c.processor->set_reference(in, deadline); !st) return failed(st);
    c.last.reference = true;
    return {};
  }
  if (auto st = c.processor->process(in, c.result, deadline); !st) return failed(st);
  c.processed = true;
  auto& rec = c.last.record;
  rec.features = std::int64_t(c.result.points.size());
  rec.mean_dh_mm = c.result.dh.mean;
  count_alarm_candidates(c);
  rec.max_dh_mm = c.last.max_abs_dh_mm;
  return {};
}

void ProcessStep::count_alarm_candidates(StepContext& c) {
  auto& e = c.last;
  e.significant = 0;
  e.max_abs_dh_mm = 0;
  for (const auto& p : c.result.points) {
    const double dh = std::abs(p.d_mm.z());
    e.max_abs_dh_mm = std::max(e.max_abs_dh_mm, dh);
    if (p.test.significant && dh > c.config.alarm_dh_limit_mm) ++e.significant;
  }
  const auto& t = c.settings;
  const double needed = std::max(double(t.alarm_min_points), t.alarm_min_fraction * double(c.result.points.size()));
  e.record.significant = e.significant >= needed;
}

}  // namespace firmware::cycle
