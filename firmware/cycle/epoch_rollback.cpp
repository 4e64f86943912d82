#include "firmware/cycle/epoch_rollback.hpp"

#include <cstdio>

#include "core/common/directory.hpp"
#include "core/common/path_buffer.hpp"

namespace firmware::cycle {

void EpochRollback::fail_stored(StepContext& c, const std::string& reason) {
  auto& rec = c.last.record;
  if (rec.id == 0) return;  // not stored at all: the event (or stderr) is all there is
  c.last.mark_failed(reason);
  if (auto st = c.db.update_epoch(rec); !st)
    std::fprintf(stderr, "rgbdmon run: epoch %lld not marked failed: %s\n", (long long)rec.id, st.message().c_str());
}

void EpochRollback::discard(StepContext& c, const std::string& reason) {
  auto& rec = c.last.record;
  c.db.rollback();  // the epoch's rows, results, reference setting and events of persist
  if (rec.id > 0) {
    if (auto st = c.ring.remove(rec.id); !st)
      std::fprintf(stderr, "rgbdmon run: raw files of epoch %lld not removed: %s\n", (long long)rec.id,
                   st.message().c_str());
    core::PathBuffer reports;
    reports.format("%s/reports/%lld", c.data_dir.c_str(), (long long)rec.id);
    if (reports.ok()) (void)core::remove_tree(reports.c_str());
  }
  c.last.mark_failed(reason);
  c.last.reference = false;
  c.processed = false;  // nothing of its results is stored, none is queued
  rec.id = 0;
  if (auto id = c.db.add_epoch(rec)) rec.id = *id;
  else std::fprintf(stderr, "rgbdmon run: failed epoch not stored (%s): %s\n", reason.c_str(), id.message().c_str());
  c.event(storage::EventLevel::Error, reason);
}

}  // namespace firmware::cycle
