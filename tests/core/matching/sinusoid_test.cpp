// The sub-pixel refiner on a DIC-Challenge-2.0-type sinusoidal displacement field (issue 12
// item 4): an analytic speckle pattern (a sum of Gaussian speckles, evaluated exactly at the
// displaced coordinates: no resampling), u(x) = 0.1 px sin(2 pi x / T) for the periods T of
// the challenge's samples, 8-bit with 1 DN noise in both images; the refiner's RMS error in
// u and v over a grid of subsets against the analytic field at the subset centre.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/matching/subpixel_refiner.hpp"
#include "tests/core/matching/speckle_pattern.hpp"

using namespace core::matching;

namespace {

constexpr double kAmplitudePx = 0.1;

struct SineRms {
  double u = 0, v = 0;
  size_t n = 0;
};

SineRms sine_field_rms(double period, int radius) {
  const cv::Size size(480, 120);
  const test_matching::SpecklePattern pattern(size, 7, 1.5, 0.04);
  auto field = [&](cv::Point2d p) { return cv::Point2d(kAmplitudePx * std::sin(2 * CV_PI * p.x / period), 0); };
  const cv::Mat ref = pattern.render([](cv::Point2d) { return cv::Point2d(0, 0); }, 1, 0, 1.0, 11);
  const cv::Mat cur = pattern.render(field, 1, 0, 1.0, 12);
  std::vector<cv::KeyPoint> kp;
  const int b = radius + 4;
  for (int y = b; y < size.height - b; y += 6)
    for (int x = b; x < size.width - b; x += 3) kp.emplace_back(cv::Point2f(float(x), float(y)), 1.f);
  WorkerPool pool(1);
  SubpixelRefiner refiner(radius, size.width, size.height, kp.size(), 1);
  EXPECT_TRUE(refiner.prepare_reference(ref, kp, pool).ok());
  EXPECT_TRUE(refiner.set_current(cur, pool).ok());
  SineRms r;
  for (size_t i = 0; i < kp.size(); ++i) {
    Refinement out;
    if (!refiner.refine(int(i), 0, 0, 0, out)) continue;
    const cv::Point c = refiner.centre(int(i));
    const double du = out.u - field(cv::Point2d(c.x, c.y)).x;
    r.u += du * du;
    r.v += out.v * out.v;
    ++r.n;
  }
  EXPECT_GT(r.n, kp.size() * 9 / 10) << "period " << period;
  r.u = std::sqrt(r.u / double(r.n));
  r.v = std::sqrt(r.v / double(r.n));
  return r;
}

}  // namespace

TEST(SubpixelRefiner, SinusoidalDisplacementField) {
  // measured (docs/matching.md, subset radius 10 = 21 x 21 px, the default): RMS u 0.0439 /
  // 0.0135 / 0.0058 / 0.0033 px; the affine subset averages a short period away (the goal
  // <= 0.01 px needs a second-order shape function: not built). v (no motion) 0.0048 at T 30, 0.0027-0.0029 otherwise.
  struct Row {
    double period, max_rms_u, max_rms_v;
  };
  for (const Row row : {Row{30, 0.053, 0.0058}, Row{60, 0.0165, 0.0035}, Row{100, 0.0072, 0.0033},
                        Row{200, 0.0042, 0.0033}}) {
    const SineRms r = sine_field_rms(row.period, 10);
    std::printf("[ figures ] sinusoid T %3.0f px, amplitude %.1f px, subset 21x21: RMS error u %.4f v %.4f px over %zu "
                "subsets\n",
                row.period, kAmplitudePx, r.u, r.v, r.n);
    EXPECT_LT(r.u, row.max_rms_u) << "period " << row.period;
    EXPECT_LT(r.v, row.max_rms_v) << "period " << row.period;
  }
}
