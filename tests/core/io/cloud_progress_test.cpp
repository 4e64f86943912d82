// read_point_cloud() with PointCloud::progress (the appliance's "image and scan: ..., scan
// N % done" lines): the points read of the points the header announces, every 4096 points,
// rising, at most 100 %, on the reading thread; a format without a count says nothing
// known (NaN); after the read the meter says nothing known again.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/common/progress_meter.hpp"
#include "core/io/point_cloud.hpp"
#include "test_files.hpp"

namespace {

using namespace core::io;

struct Seen {
  core::ProgressMeter meter;
  std::vector<double> fractions;
  std::vector<std::uint64_t> totals;
  Seen() {
    fractions.reserve(1000);
    meter.set_observer(
        [](void* p) {
          auto& s = *static_cast<Seen*>(p);
          s.fractions.push_back(s.meter.fraction());
          s.totals.push_back(s.meter.total());
          return true;
        },
        this);
  }
};

PointCloud cloud_of(size_t n) {
  PointCloud c(n);
  for (size_t i = 0; i < n; ++i) EXPECT_TRUE(c.points.try_emplace(float(i % 100), float(i / 100), 1.0f));
  return c;
}

TEST(CloudProgress, PlyReportsPointsReadOfTheHeadersCount) {
  const auto file = io_test::scratch_dir() / "progress.ply";
  ASSERT_TRUE(write_ply(file, cloud_of(20000)));
  Seen seen;
  PointCloud in(30000);
  in.progress = &seen.meter;
  ASSERT_TRUE(read_point_cloud(file, in));
  EXPECT_EQ(in.points.size(), 20000u);
  ASSERT_EQ(seen.fractions.size(), 20000u / 4096);  // every 4096 points
  for (size_t i = 0; i < seen.fractions.size(); ++i) {
    EXPECT_EQ(seen.totals[i], 20000u);
    EXPECT_DOUBLE_EQ(seen.fractions[i], double((i + 1) * 4096) / 20000.0);
    EXPECT_LE(seen.fractions[i], 1.0);
    if (i) {
      EXPECT_GT(seen.fractions[i], seen.fractions[i - 1]);
    }
  }
  EXPECT_TRUE(std::isnan(seen.meter.fraction())) << "the read is over";
}

TEST(CloudProgress, AFormatWithoutACountSaysNothingKnown) {
  const auto file = io_test::scratch_dir() / "progress.xyz";
  std::string text;
  for (int i = 0; i < 5000; ++i) text += std::to_string(i) + " 1 2\n";
  io_test::write_file(file, text);
  Seen seen;
  PointCloud in(6000);
  in.progress = &seen.meter;
  ASSERT_TRUE(read_point_cloud(file, in));
  ASSERT_EQ(seen.fractions.size(), 1u);
  EXPECT_TRUE(std::isnan(seen.fractions[0]));
  EXPECT_TRUE(std::isnan(seen.meter.fraction()));
}

}  // namespace
