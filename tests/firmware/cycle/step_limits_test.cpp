// The epoch cycle's steps cut short at their time limits (issue #3 item 5), on the simulated
// board: processing stops at its core::Deadline, persist interrupts SQLite and the raw-file
// copy, rolls the epoch back and records it failed; the next epoch runs normally. The step
// clock is the real one plus an offset that the test moves from the cycle's trace marks, so
// a limit passes at a chosen point whatever the machine's speed (no timed assertion).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "firmware/cycle/epoch_cycle.hpp"
#include "firmware/config/board_mapping.hpp"
#include "board/sim/sim_board.hpp"
#include "tests/firmware/cycle/sim_config.hpp"
#include "tests/firmware/cycle/stored_events.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace firmware;
using namespace std::chrono_literals;

// Real time plus an offset that jump() moves forward.
class JumpingClock final : public hal::clock::Clock {
 public:
  hal::clock::TimePoint now() const override { return real_.now() + hal::clock::Duration(offset_.load()); }
  void sleep_for(hal::clock::Duration d) override { real_.sleep_for(d); }
  void jump(hal::clock::Duration d) { offset_ += d.count(); }

 private:
  hal::clock::SteadyClock real_;
  std::atomic<long long> offset_{0};
};

cycle::CycleSettings settings() {
  cycle::CycleSettings s;
  s.instrument = 2000ms;
  s.ping_attempts = 3;
  s.acquire = 20000ms;
  s.power_settle = 20ms;
  return s;
}

// Board, storage and cycle in one temporary data directory; the clock jumps by `jump` when
// the trace mark `at` comes while armed (once).
struct Rig {
  rgbdmon_test::TempDir tmp;
  fs::path data;
  firmware::config::Config cfg = rgbdmon_test::small_sim_config("limits");
  storage::Storage db;
  storage::RawRing ring;
  JumpingClock clock;
  std::unique_ptr<board::sim::SimBoard> board;
  std::unique_ptr<cycle::EpochCycle> cycle;
  const char* at = nullptr;
  hal::clock::Duration jump{0};

  Rig() : data(tmp.file("data")) {
    fs::create_directories(data);
    EXPECT_TRUE(db.open(data / "rgbdmon.db"));
    EXPECT_TRUE(ring.open(data / "raw", 64u << 20, 32));
    board::sim::SimBoardOptions opt;
    opt.loads_mm = {0, 2, 4};
    opt.scan_points = 40000;
    opt.reply_timeout = 200ms;
    opt.retries = 0;
    board = std::make_unique<board::sim::SimBoard>(firmware::config::board_settings(cfg), data, opt);
    auto st = board->start();
    EXPECT_TRUE(st) << (st ? "" : st.message());
    auto devices = board->devices();
    devices.step_clock = &clock;
    cycle = std::make_unique<cycle::EpochCycle>(cfg, devices, db, ring, data, settings());
    cycle->set_trace([this](const char* mark) {
      if (at && std::strcmp(mark, at) == 0) clock.jump(jump), at = nullptr;
    });
    auto cs = cycle->start();
    EXPECT_TRUE(cs) << (cs ? "" : cs.message());
  }
  const cycle::StoredEpoch& epoch() {
    if (cycle->epochs_run() > 0) cycle->sleep_until_next();
    return cycle->run_epoch_now();
  }
  bool has_event(const std::string& part) { return rgbdmon_test::has_event(db, part); }
  bool import_store_empty() {
    const fs::path store = data / "incoming";
    std::error_code ec;
    return !fs::exists(store, ec) || fs::is_empty(store, ec);
  }
};

TEST(StepLimits, ProcessingCutShortFailsTheEpochAndTheNextRuns) {
  Rig r;
  const auto ref = r.epoch();
  ASSERT_EQ(ref.record.status, "ok") << ref.record.reason;
  ASSERT_TRUE(ref.reference);

  auto s = settings();
  s.process = 5ms;
  r.cycle->set_settings(s);
  r.at = "process", r.jump = 1s;  // past the limit before the first check, however fast
  const auto cut = r.epoch();
  EXPECT_EQ(cut.record.status, "failed");
  EXPECT_EQ(cut.record.reason.rfind("process: time limit 5 ms reached after fusion", 0), 0u) << cut.record.reason;
  std::printf("[ reason  ] %s\n", cut.record.reason.c_str());
  EXPECT_TRUE(r.has_event("process: time limit 5 ms reached"));
  auto stored = r.db.epoch(cut.record.id);
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->status, "failed");
  EXPECT_EQ(*r.db.result_count(cut.record.id), 0);
  EXPECT_FALSE(r.board->gpio().level("INSTR_PWR")) << "instrument powered down";
  EXPECT_EQ(r.cycle->reference_epoch(), ref.record.id);

  r.cycle->set_settings(settings());
  const auto next = r.epoch();
  EXPECT_EQ(next.record.status, "ok") << next.record.reason;
  EXPECT_GT(next.record.features, 100);
  EXPECT_EQ(*r.db.result_count(next.record.id), next.record.features);
}

// What a persist cut short leaves: one failed row with the reason, no results, no raw
// files, no reports, the reference untouched, the bundle gone from the import store.
void expect_discarded(Rig& r, const cycle::StoredEpoch& e, std::int64_t reference, const std::string& why) {
  std::printf("[ reason  ] %s\n", e.record.reason.c_str());
  EXPECT_EQ(e.record.status, "failed");
  EXPECT_EQ(e.record.reason.rfind("persist: ", 0), 0u) << e.record.reason;
  EXPECT_NE(e.record.reason.find(why), std::string::npos) << e.record.reason;
  ASSERT_GT(e.record.id, 0) << "the failed epoch is recorded";
  auto stored = r.db.epoch(e.record.id);
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->status, "failed");
  EXPECT_EQ(stored->reason, e.record.reason);
  EXPECT_EQ(*r.db.result_count(e.record.id), 0) << "the results rolled back";
  EXPECT_FALSE(r.ring.has(e.record.id)) << "its raw files removed";
  EXPECT_FALSE(fs::exists(r.data / "reports" / std::to_string(e.record.id))) << "its reports removed";
  EXPECT_TRUE(r.ring.has(reference)) << "the reference's raw files untouched";
  EXPECT_EQ(*r.db.reference(), reference);
  EXPECT_TRUE(r.has_event(e.record.reason));
  EXPECT_TRUE(r.import_store_empty());
  EXPECT_TRUE(r.db.quick_check());
}

TEST(StepLimits, PersistCutShortInSqliteRollsTheEpochBack) {
  Rig r;
  const auto ref = r.epoch();
  ASSERT_EQ(ref.record.status, "ok") << ref.record.reason;
  const auto epochs_before = *r.db.epoch_count();
  r.at = "persist", r.jump = 31s;  // the default persist limit is 30 s
  const auto cut = r.epoch();
  expect_discarded(r, cut, ref.record.id, "time limit 30000 ms reached (statement interrupted)");
  EXPECT_EQ(*r.db.epoch_count(), epochs_before + 1) << "one row for the failed epoch, nothing else";

  const auto next = r.epoch();
  EXPECT_EQ(next.record.status, "ok") << next.record.reason;
  EXPECT_EQ(*r.db.result_count(next.record.id), next.record.features);
  EXPECT_TRUE(r.ring.has(next.record.id));
}

TEST(StepLimits, PersistCutShortInTheRawFileCopyRollsTheEpochBack) {
  Rig r;
  const auto ref = r.epoch();
  ASSERT_EQ(ref.record.status, "ok") << ref.record.reason;
  r.at = "raw files", r.jump = 31s;  // after the rows and the reports, before the first raw file
  const auto cut = r.epoch();
  expect_discarded(r, cut, ref.record.id, "raw ring: time limit 30000 ms reached after 0 files of ");

  const auto next = r.epoch();
  EXPECT_EQ(next.record.status, "ok") << next.record.reason;
  EXPECT_TRUE(r.ring.has(next.record.id));
  EXPECT_TRUE(fs::exists(r.data / "reports" / std::to_string(next.record.id) / "displacements.csv"));
}

}  // namespace
