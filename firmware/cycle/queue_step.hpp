#pragma once
// QueueStep: the stored epoch's summary and points into the uplink's outbox (in the
// epoch's transaction: nothing is sent before the commit), and the reference's geometry
// when this epoch became the reference. A confirmed alarm is sent once the epoch is
// committed (EpochCycle), other records on the uplink's schedule.
#include "firmware/cycle/record_mapper.hpp"
#include "firmware/cycle/reference_step.hpp"
#include "firmware/cycle/step_context.hpp"

namespace firmware::cycle {

class QueueStep {
 public:
  QueueStep(RecordMapper& mapper, ReferenceStep& reference) : mapper_(mapper), reference_(reference) {}
  StepStatus run(StepContext& c);

 private:
  RecordMapper& mapper_;
  ReferenceStep& reference_;
};

}  // namespace firmware::cycle
