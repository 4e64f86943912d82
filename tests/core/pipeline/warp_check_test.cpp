// WarpCheck: a match's subset warp against the median of its neighbours' on the same surface.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/pipeline/warp_check.hpp"

namespace {

using core::matching::Match;

// A 10 x 10 grid of matches 20 px apart, all with the warp `a` (du/dx du/dy dv/dx dv/dy).
std::vector<Match> grid(float a0, float a1, float a2, float a3) {
  std::vector<Match> m;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) {
      Match k;
      k.id = int(m.size());
      k.ref_u = 100 + 20 * x;
      k.ref_v = 100 + 20 * y;
      k.affine[0] = a0, k.affine[1] = a1, k.affine[2] = a2, k.affine[3] = a3;
      m.push_back(k);
    }
  return m;
}

TEST(WarpCheck, ARotationNoNeighbourSharesStandsOut) {
  auto m = grid(0.01f, 0, 0, 0.01f);  // a 1 % zoom everywhere: no deviation
  m[45].affine[1] = -0.1f;              // a rotation of 0.1 rad at one match
  m[45].affine[2] = 0.1f;
  std::vector<double> d(m.size(), 5.6);
  core::pipeline::WarpCheck w(640, 480, m.size());
  w.run(m, d, 0.02);
  EXPECT_NEAR(w.deviation(45), std::sqrt(0.02), 1e-6);
  EXPECT_NEAR(w.deviation(0), 0, 1e-6);
  EXPECT_NEAR(w.deviation(44), 0, 1e-6);  // the median ignores the one neighbour that differs
}

TEST(WarpCheck, OnlyNeighboursOnTheSameSurfaceCount) {
  auto m = grid(0, 0, 0, 0);
  std::vector<double> d(m.size(), 5.6);
  // the left half is a beam 0.6 m nearer whose subsets rotate by 0.03 rad: no deviation on
  // either side of the depth edge
  for (size_t i = 0; i < m.size(); ++i)
    if (i % 10 < 5) d[i] = 5.0, m[i].affine[1] = -0.03f, m[i].affine[2] = 0.03f;
  d[99] = NAN;  // no D: not judged
  core::pipeline::WarpCheck w(640, 480, m.size());
  w.run(m, d, 0.02);
  for (size_t i = 0; i < 99; ++i) EXPECT_NEAR(w.deviation(i), 0, 1e-6) << i;
  EXPECT_TRUE(std::isnan(w.deviation(99)));
}

TEST(WarpCheck, TooFewMatchesAreNotJudged) {
  auto m = grid(0, 0, 0, 0);
  m.resize(3);
  std::vector<double> d(m.size(), 5.6);
  core::pipeline::WarpCheck w(640, 480, 100);
  w.run(m, d, 0.02);
  for (size_t i = 0; i < m.size(); ++i) EXPECT_TRUE(std::isnan(w.deviation(i)));
}

}  // namespace
