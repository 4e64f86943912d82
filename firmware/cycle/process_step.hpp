#pragma once
// ProcessStep: the epoch against the reference (core::pipeline::EpochProcessor, cut short
// by a core::Deadline at the process limit: "time limit <ms> ms reached ..."). Without a
// reference the epoch becomes it. Counts the alarm candidates: significant points beyond
// dh_limit_mm, at least alarm_min_points of them and alarm_min_fraction of the accepted.
#include "firmware/cycle/step_context.hpp"

namespace firmware::cycle {

class ProcessStep {
 public:
  StepStatus run(StepContext& c);

 private:
  static void count_alarm_candidates(StepContext& c);
};

}  // namespace firmware::cycle
