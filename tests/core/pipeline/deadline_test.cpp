// EpochProcessor under a time limit (core/common/deadline.hpp): a far deadline changes
// nothing in the results (the same displacements, bit for bit, as without one); an expired
// one stops set_reference() and process() with PipelineError::TimeLimit naming the limit and
// the stage, and the processor is usable again with the next epoch. The simulated beam at a
// small size (648 x 486, 40k scan points), through the files as in the field.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>
#include <vector>

#include "core/common/deadline.hpp"
#include "core/pipeline/epoch_processor.hpp"
#include "hal/sim/simulator.hpp"
#include "tests/core/pipeline/loaded_epoch.hpp"

namespace fs = std::filesystem;
using core::pipeline::PipelineError;

namespace {

class ProcessorDeadline : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("rgbdmon-deadline-" + std::to_string(getpid()));
    fs::remove_all(dir_);
    hal::sim::SimConfig sc;
    sc.width = 648;
    sc.height = 486;
    sc.pixel_angle_arcsec = 73.2;
    sc.scan_points = 40000;
    sc.loads_mm = {0, 6.0};
    hal::sim::Simulator sim(sc);
    std::vector<hal::sim::EpochReport> reports;
    ASSERT_TRUE(sim.run(dir_, reports).ok());
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void SetUp() override {
    ASSERT_NO_FATAL_FAILURE(rgbdmon_test::load_epoch(dir_ / "epoch-00", ref_));
    ASSERT_NO_FATAL_FAILURE(rgbdmon_test::load_epoch(dir_ / "epoch-01", cur_));
    cfg_.capacities.max_width = 648;
    cfg_.capacities.max_height = 486;
    cfg_.capacities.max_points = 80000;
    cfg_.matcher.max_features = 5000;
    cfg_.matcher.threads = 2;
  }
  static fs::path dir_;
  core::pipeline::ProcessorConfig cfg_;
  rgbdmon_test::LoadedEpoch ref_{80000}, cur_{80000};
};

fs::path ProcessorDeadline::dir_;

TEST_F(ProcessorDeadline, AFarDeadlineGivesTheSameDisplacements) {
  core::pipeline::EpochProcessor plain(cfg_), limited(cfg_);
  core::pipeline::EpochResult a, b;
  plain.reserve(a);
  limited.reserve(b);
  const auto far = core::Deadline::after(std::chrono::minutes(10));
  ASSERT_TRUE(plain.set_reference(ref_.input()).ok());
  ASSERT_TRUE(limited.set_reference(ref_.input(), far).ok());
  auto sa = plain.process(cur_.input(), a);
  ASSERT_TRUE(sa.ok()) << sa.message();
  auto sb = limited.process(cur_.input(), b, far);
  ASSERT_TRUE(sb.ok()) << sb.message();
  ASSERT_GT(a.points.size(), 100u);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    const auto &p = a.points[i], &q = b.points[i];
    ASSERT_EQ(p.id, q.id) << i;
    ASSERT_EQ(p.cur_u, q.cur_u) << i;
    ASSERT_EQ(p.cur_v, q.cur_v) << i;
    ASSERT_EQ(p.d_mm.x(), q.d_mm.x()) << i;
    ASSERT_EQ(p.d_mm.y(), q.d_mm.y()) << i;
    ASSERT_EQ(p.d_mm.z(), q.d_mm.z()) << i;
    ASSERT_EQ(p.sigma_dh_mm, q.sigma_dh_mm) << i;
  }
  EXPECT_EQ(a.dh.mean, b.dh.mean);
  EXPECT_EQ(a.match_stats.accepted, b.match_stats.accepted);
}

// progress() as a watcher sees it from the deadline's clock reads on the calling thread
// (the appliance's progress lines, rgbdmon process on a tty): NaN between the calls, within
// 0..1 and never falling during one, the refinement's features seen in between.
struct ProgressReads {
  const core::pipeline::EpochProcessor* proc = nullptr;
  std::thread::id thread = std::this_thread::get_id();
  std::vector<double> seen;
  static core::Deadline::Ticks now(const void* self) {
    auto& r = *static_cast<ProgressReads*>(const_cast<void*>(self));
    if (std::this_thread::get_id() == r.thread && r.seen.size() < r.seen.capacity()) r.seen.push_back(r.proc->progress());
    return std::chrono::steady_clock::now().time_since_epoch();
  }
  core::Deadline deadline() {
    seen.clear();
    seen.reserve(100000);
    return core::Deadline::at(core::Deadline::Ticks::max(), std::chrono::milliseconds(0), &now, this);
  }
};

void expect_rising(const std::vector<double>& seen, const char* call) {
  ASSERT_GT(seen.size(), 3u) << call;
  for (size_t i = 0; i < seen.size(); ++i) {
    ASSERT_FALSE(std::isnan(seen[i])) << call << " read " << i;
    ASSERT_GE(seen[i], 0.0) << call;
    ASSERT_LE(seen[i], 1.0) << call;
    if (i) {
      ASSERT_GE(seen[i], seen[i - 1]) << call << " read " << i;
    }
  }
}

TEST_F(ProcessorDeadline, ProgressRisesThroughTheStagesAndIsNaNBetweenCalls) {
  core::pipeline::EpochProcessor proc(cfg_);
  core::pipeline::EpochResult r;
  proc.reserve(r);
  EXPECT_TRUE(std::isnan(proc.progress()));
  ProgressReads reads;
  reads.proc = &proc;
  ASSERT_TRUE(proc.set_reference(ref_.input(), reads.deadline()).ok());
  expect_rising(reads.seen, "set_reference");
  EXPECT_TRUE(std::isnan(proc.progress()));
  auto st = proc.process(cur_.input(), r, reads.deadline());
  ASSERT_TRUE(st.ok()) << st.message();
  expect_rising(reads.seen, "process");
  EXPECT_TRUE(std::isnan(proc.progress()));
  EXPECT_EQ(reads.seen.front(), 0.0);
  EXPECT_GE(reads.seen.back(), 0.9);
  // the refinement's reads (every 64 features per thread) lie between 40 and 90 %
  const auto inside = std::count_if(reads.seen.begin(), reads.seen.end(), [](double f) { return f > 0.4 && f < 0.9; });
  EXPECT_GT(inside, 5) << "refinement reads among " << reads.seen.size();
}

TEST_F(ProcessorDeadline, AnExpiredDeadlineStopsWithTheLimitAndTheStageThenTheNextEpochRuns) {
  core::pipeline::EpochProcessor proc(cfg_);
  core::pipeline::EpochResult r;
  proc.reserve(r);
  const auto expired = core::Deadline::after(std::chrono::milliseconds(0));

  auto st = proc.set_reference(ref_.input(), expired);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code(), PipelineError::TimeLimit);
  EXPECT_EQ(st.message().rfind("time limit 0 ms reached after fusion", 0), 0u) << st.message();

  ASSERT_TRUE(proc.set_reference(ref_.input()).ok()) << "a stopped reference leaves the processor usable";
  st = proc.process(cur_.input(), r, expired);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code(), PipelineError::TimeLimit);
  EXPECT_EQ(st.message().rfind("time limit 0 ms reached after fusion", 0), 0u) << st.message();

  st = proc.process(cur_.input(), r, core::Deadline::after(std::chrono::minutes(10)));
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_GT(r.points.size(), 100u);
}

}  // namespace
