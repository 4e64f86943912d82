// Heap use of the epoch cycle after warm-up, with the global allocation functions replaced
// (tests/bench/alloc_counter: operator new/delete and the malloc family). Every allocation
// is attributed by the thread scope it happens in: the project's own code, OpenCV's
// internal temporaries (core::OpenCvScope), C libraries (core::LibraryScope: SQLite), the
// simulated devices (hal::sim::SimulationScope: the simulated beam rendering and exporting
// its bundle in this process, the simulated instrument, LVDT and GPIO threads).
// Asserted after warm-up (epochs 1 and 2: the reference, the first processed epoch): the
// own code makes no operator new and no malloc-family call in any step of an epoch, and the
// live heap does not grow from one epoch to the next. The other sources are printed as
// figures.
// RGBDMON_ALLOC_TRACE=1 prints a backtrace of every own allocation in the measured epochs
// (resolve the exe offsets with addr2line -f -C -e firmware_cycle_alloc_test).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "firmware/cycle/epoch_cycle.hpp"
#include "firmware/config/board_mapping.hpp"
#include "board/sim/sim_board.hpp"
#include "tests/bench/alloc_counter.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace firmware;
using bench::AllocSource;

constexpr int kStates = int(cycle::CycleState::PowerDown) + 1;

// Own operator new and malloc-family calls of one step.
struct OwnCalls {
  size_t news = 0, mallocs = 0;
};

TEST(EpochCycleHeap, NoOwnAllocationPerEpochAfterWarmUp) {
  rgbdmon_test::TempDir tmp;
  const fs::path data = tmp.file("data");
  fs::create_directories(data);
  firmware::config::Config c;
  c.schedule_interval_s = 3600;
  c.station_tolerance_mm = 3.0;
  c.control_points = {{"CP1", 10.0, 25.0, 1.5}};
  c.alarm_dh_limit_mm = 5.0;
  c.alarm_significance = 0.05;
  c.capacities = {648, 486, 60000, 5000, 16};
  c.instrument.protocol = "sim";
  c.instrument.path = "auto";
  c.instrument.baud = 115200;
  c.lvdt.baud = 9600;
  c.lvdt.address = 1;
  c.lvdt.function = 3;
  c.gpio = {"sim", "INSTR_PWR", "", "", "ALARM_OUT", ""};
  storage::Storage db;
  ASSERT_TRUE(db.open(data / "rgbdmon.db"));
  storage::RawRing ring;
  ASSERT_TRUE(ring.open(data / "raw", 64u << 20, 32));
  board::sim::SimBoardOptions opt;
  opt.loads_mm = {0, 1, 1, 1, 1, 1};  // below the alarm limit: no re-measurement
  opt.scan_points = 40000;
  opt.import_settle = std::chrono::milliseconds(0);  // two looks per epoch: the same count each epoch
  board::sim::SimBoard board(firmware::config::board_settings(c), data, opt);
  ASSERT_TRUE(board.start());
  cycle::CycleSettings s;
  s.power_settle = std::chrono::milliseconds(10);
  cycle::EpochCycle cyc(c, board.devices(), db, ring, data, s);
  ASSERT_TRUE(cyc.start());

  // Own calls per step: the hook runs before each step; the calls since the last hook
  // belong to the step the cycle is still in (the last step's are added after the epoch).
  bench::AllocCounts mark;
  OwnCalls per_state[kStates] = {};
  const auto add_since_mark = [&](cycle::CycleState s) {
    const auto now = bench::alloc_counts(AllocSource::Own);
    per_state[int(s)].news += now.news - mark.news;
    per_state[int(s)].mallocs += now.mallocs - mark.mallocs;
    mark = now;
  };
  cyc.set_between_steps([&] { add_since_mark(cyc.state()); });
  constexpr int kWarmUp = 2, kEpochs = 5;
  const bool trace = std::getenv("RGBDMON_ALLOC_TRACE") != nullptr;
  long long live_after[kEpochs] = {};
  for (int i = 0; i < kEpochs; ++i) {
    if (i) cyc.sleep_until_next();
    const bool measured = i >= kWarmUp;
    std::fill(std::begin(per_state), std::end(per_state), OwnCalls{});
    bench::alloc_reset();
    bench::alloc_counting(true);
    if (measured && trace) {
      std::fprintf(stderr, "-- epoch %d\n", i + 1);
      bench::alloc_trace_own(true);
    }
    mark = {};
    const auto& e = cyc.run_epoch_now();
    add_since_mark(cycle::CycleState::PowerDown);
    bench::alloc_trace_own(false);
    bench::alloc_counting(false);
    live_after[i] = bench::alloc_live_bytes();
    ASSERT_EQ(e.record.status, "ok") << e.record.reason;
    if (!measured) continue;
    std::printf("epoch %d (after warm-up), heap allocations by source:\n", i + 1);
    for (int k = 0; k < bench::kAllocSources; ++k) {
      const auto n = bench::alloc_counts(AllocSource(k));
      std::printf("  %-32s operator new %6zu  malloc-family %6zu  %10zu bytes\n", bench::to_string(AllocSource(k)),
                  n.news, n.mallocs, n.bytes);
    }
    for (int k = 1; k < kStates; ++k) {
      const char* step = cycle::to_string(cycle::CycleState(k));
      EXPECT_EQ(per_state[k].news, 0u) << "epoch " << i + 1 << ", step " << step
                                       << ": own operator new calls (RGBDMON_ALLOC_TRACE=1 shows where)";
      EXPECT_EQ(per_state[k].mallocs, 0u) << "epoch " << i + 1 << ", step " << step
                                          << ": own malloc-family calls (RGBDMON_ALLOC_TRACE=1 shows where)";
    }
    EXPECT_GT(bench::alloc_counts(AllocSource::Simulation).news, 0u);  // the counter and the scopes work
  }
  std::printf("live heap after epochs 3, 4, 5: %lld, %lld, %lld bytes\n", live_after[2], live_after[3], live_after[4]);
  EXPECT_LT(live_after[4] - live_after[2], 256 * 1024) << "the live heap grows per epoch";
}

}  // namespace
