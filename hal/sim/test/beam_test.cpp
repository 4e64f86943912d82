// The beam's deflection field, its material map and the truth built on them.
#include <gtest/gtest.h>

#include <cmath>

#include "hal/sim/beam_deflection.hpp"
#include "hal/sim/beam_truth.hpp"

using namespace hal::sim;
using core::geometry::Vec3;

namespace {
constexpr double kDelta = 0.012099;
}

TEST(BeamDeflection, MidspanSlopeSymmetryAndContinuity) {
  const BeamDeflection b{BeamGeometry{}};
  const double L = b.geometry().span;
  EXPECT_NEAR(b.w(0, kDelta), kDelta, 1e-15);
  EXPECT_NEAR(b.slope(0, kDelta), 0, 1e-15);
  EXPECT_NEAR(b.slope(-L / 2, kDelta), 3 * kDelta / L, 1e-15);
  EXPECT_NEAR(b.slope(L / 2, kDelta), -3 * kDelta / L, 1e-15);
  EXPECT_NEAR(b.w(-L / 2, kDelta), 0, 1e-15);
  EXPECT_NEAR(b.w(L / 2, kDelta), 0, 1e-15);
  for (double X = 0; X <= L / 2 + 0.08; X += 0.013) {
    EXPECT_NEAR(b.w(X, kDelta), b.w(-X, kDelta), 1e-16);
    EXPECT_NEAR(b.slope(X, kDelta), -b.slope(-X, kDelta), 1e-16);
  }
  // Continuous in w and slope across the supports; overhangs rotate rigidly (upwards).
  const double e = 1e-9;
  EXPECT_NEAR(b.w(L / 2 - e, kDelta), b.w(L / 2 + e, kDelta), 1e-10);
  EXPECT_NEAR(b.slope(L / 2 - e, kDelta), b.slope(L / 2 + e, kDelta), 1e-10);
  EXPECT_NEAR(b.w(L / 2 + 0.08, kDelta), -3 * kDelta / L * 0.08, 1e-15);
  EXPECT_LT(b.w(-L / 2 - 0.05, kDelta), 0);
  // Numerical derivatives agree with slope() and curvature().
  for (double X : {-0.55, -0.31, -0.02, 0.17, 0.44}) {
    const double h = 1e-6;
    EXPECT_NEAR((b.w(X + h, kDelta) - b.w(X - h, kDelta)) / (2 * h), b.slope(X, kDelta), 1e-9);
    EXPECT_NEAR((b.slope(X + h, kDelta) - b.slope(X - h, kDelta)) / (2 * h), b.curvature(X, kDelta), 1e-8);
  }
}

TEST(BeamDeflection, MaterialMapRoundTrip) {
  const BeamDeflection b{BeamGeometry{}};
  double worst = 0;
  for (double X = -0.58; X <= 0.58; X += 0.0137)
    for (double Z = -0.12; Z <= 0.12; Z += 0.0111) {
      const Eigen::Vector2d p = b.forward(X, Z, kDelta);
      const Eigen::Vector2d m = b.inverse(p.x(), p.y(), kDelta);
      worst = std::max(worst, std::hypot(m.x() - X, m.y() - Z));
    }
  EXPECT_LT(worst, 1e-12);
  // Top fibres move towards midspan, bottom fibres away from it.
  EXPECT_GT(b.forward(-0.4, 0.12, kDelta).x(), -0.4);
  EXPECT_LT(b.forward(-0.4, -0.12, kDelta).x(), -0.4);
  EXPECT_LT(b.forward(0.4, 0.12, kDelta).x(), 0.4);
}

TEST(BeamTruth, TopFibreNearSupportMovesAxially) {
  const Vec3 centre(512345.678, 5012350.7, 210.0);
  const BeamTruth t(BeamGeometry{}, centre, {0.0, 0.003841, kDelta});
  const double L = 1.0, X = -L / 2 + 0.01, Z = 0.115;
  const Vec3 ref = t.world({X, Z}, 0);
  EXPECT_TRUE(t.on_beam_front(ref, 0.002));
  EXPECT_FALSE(t.on_beam_front(ref, 0.01));  // 5 mm below the top edge
  EXPECT_FALSE(t.on_beam_front(ref + Vec3(0, 0.6, 0), 0.0));  // the wall behind
  const Vec3 d = t.displacement(ref, 0, 2);
  // s = 0.01: w' = delta (3 L^2 - 12 s^2) / L^3, w = delta s (3 L^2 - 4 s^2) / L^3
  const double s = 0.01;
  EXPECT_NEAR(d.x(), Z * kDelta * (3 - 12 * s * s), 1e-9);  // ~ +4.2 mm, towards midspan
  EXPECT_NEAR(d.z(), -kDelta * s * (3 - 4 * s * s), 1e-9);
  EXPECT_EQ(d.y(), 0.0);
  // Between two loaded epochs: the displacements compose.
  const Vec3 d01 = t.displacement(ref, 0, 1);
  const Vec3 d12 = t.displacement(ref + d01, 1, 2);
  EXPECT_NEAR((d01 + d12 - d).norm(), 0, 1e-9);
  // Midspan moves down by exactly delta.
  EXPECT_NEAR(t.displacement(t.world({0, 0}, 0), 0, 2).z(), -kDelta, 1e-9);
}
