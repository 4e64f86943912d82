#pragma once
// PersistStep: the epoch into storage, inside the transaction EpochCycle began: the
// epochs row, the results, the reports (<data>/reports/<id>/: displacements.csv,
// dh_map.png, deflection.png), the raw files into the RawRing ("raw files" trace mark)
// and the reference setting when this epoch became it. Its limit interrupts SQLite
// (Storage::set_deadline) and stops the raw-file copy; a failure past the limit is a
// Timeout (EpochCycle then rolls the epoch back: EpochRollback). The bundle leaves the
// import store whatever happens: the ring is the only raw store.
#include "core/common/deadline.hpp"
#include "core/report/deflection_plot.hpp"
#include "firmware/cycle/record_mapper.hpp"
#include "firmware/cycle/step_context.hpp"

namespace firmware::cycle {

class PersistStep {
 public:
  explicit PersistStep(RecordMapper& mapper) : mapper_(mapper) {}
  StepStatus run(StepContext& c);

 private:
  StepStatus write_reports(StepContext& c);
  StepStatus failed(const std::string& why) const;
  RecordMapper& mapper_;
  core::Deadline deadline_;                           // Storage::set_deadline points at it
  core::report::DeflectionProfile previous_profile_;  // the previous epoch's faint line
};

}  // namespace firmware::cycle
