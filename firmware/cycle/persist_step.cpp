#include "firmware/cycle/persist_step.hpp"

#include <cerrno>
#include <cstring>

#include "core/common/directory.hpp"
#include "core/common/strings.hpp"
#include "core/report/dh_map.hpp"
#include "core/report/displacement_table.hpp"
#include "firmware/cycle/bundle_loader.hpp"

namespace firmware::cycle {

using console::ControlError;
using core::fail;

StepStatus PersistStep::failed(const std::string& why) const {
  return fail(deadline_.expired() ? ControlError::Timeout : ControlError::Failed, why);
}

StepStatus PersistStep::run(StepContext& c) {
  deadline_ = c.step_deadline(c.settings.persist);
  c.db.set_deadline(&deadline_);
  struct Done {
    StepContext& c;
    ~Done() {
      c.db.set_deadline(nullptr);
      BundleLoader::drop(c);
    }
  } done{c};
  auto& rec = c.last.record;
  auto id = c.db.add_epoch(rec);
  if (!id) return failed(id.message());
  rec.id = *id;
  if (rec.alarm) c.alarm_epoch = rec.id;  // AlarmStep set the output
  if (c.processed) {
    if (auto st = c.db.add_results(rec.id, mapper_.result_rows(c.result)); !st) return failed(st.message());
    if (c.settings.reports)
      if (auto st = write_reports(c); !st) return st;
  }
  if (!c.bundle.empty()) {
    if (c.trace) c.trace("raw files");
    if (auto st = c.ring.store_dir(rec.id, c.bundle.c_str(), deadline_); !st) return failed(st.message());
  }
  if (c.last.reference && c.last.status == storage::EpochStatus::Ok) {
    if (auto st = c.db.set_reference(rec.id); !st) return failed(st.message());
    c.reference_id = rec.id;
    c.ring.protect(rec.id);
    c.event(storage::EventLevel::Info, "reference: epoch " + std::to_string(rec.id) + " is the reference");
  }
  return {};
}

StepStatus PersistStep::write_reports(StepContext& c) {  // data/reports/<id>/, paths on the stack
  if (deadline_.expired())
    return failed("time limit " + std::to_string(c.settings.persist.count()) + " ms reached before the reports");
  core::PathBuffer dir, file;
  dir.format("%s/reports/%lld", c.data_dir.c_str(), (long long)c.last.record.id);
  if (const int err = dir.ok() ? core::make_directories(dir.c_str()) : ENAMETOOLONG)
    return failed(core::strprintf("%s/reports: cannot create the epoch's folder: %s", c.data_dir.c_str(),
                                  std::strerror(err)));
  file.join(dir.view(), "displacements.csv");
  if (auto st = core::report::write_displacements_csv(file.c_str(), c.result); !st) return failed(st.message());
  file.join(dir.view(), "dh_map.png");
  if (auto st = core::report::write_dh_map(file.c_str(), c.grey, c.result); !st) return failed(st.message());
  file.join(dir.view(), "deflection.png");
  if (auto st = core::report::write_deflection_plot(file.c_str(), c.result, c.meta.sensors, &previous_profile_,
                                                    &previous_profile_);
      !st)
    return failed(st.message());
  return {};
}

}  // namespace firmware::cycle
