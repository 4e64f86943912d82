// The station check's geometry (core/geometry/station_check.hpp) on hand-computed points:
// aiming angles, polar -> E/N/H and the deviation from the known control point.
#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry/station_check.hpp"

using namespace core::geometry;

namespace {
// A station on a national grid (the contract's large coordinates), axis 1.5 m above the mark.
const Vec3 kAxis(512345.678, 5012345.678, 210.5 + 1.5);
}  // namespace

TEST(StationCheck, AimsAtAPointNorthEastOnTheHorizon) {
  // 30 m East, 40 m North, level: Hz = atan2(30, 40) = 36.8699 deg, V = 90 deg, 50 m.
  const auto a = aim_at(kAxis, kAxis + Vec3(30, 40, 0));
  EXPECT_NEAR(rad2deg(a.hz), 36.86989764584402, 1e-9);
  EXPECT_NEAR(rad2deg(a.v), 90.0, 1e-12);
  EXPECT_NEAR(a.slope_distance, 50.0, 1e-9);
}

TEST(StationCheck, AimsSouthDownAndWestInTheContractsRange) {
  // 10 m South and 10 m down: Hz = 180 deg, V = 135 deg, 10 sqrt(2) m.
  const auto s = aim_at(kAxis, kAxis + Vec3(0, -10, -10));
  EXPECT_NEAR(rad2deg(s.hz), 180.0, 1e-9);
  EXPECT_NEAR(rad2deg(s.v), 135.0, 1e-9);
  EXPECT_NEAR(s.slope_distance, 10 * std::sqrt(2.0), 1e-9);
  // West and up: Hz wraps to 270 deg (never negative), V = 45 deg.
  const auto w = aim_at(kAxis, kAxis + Vec3(-5, 0, 5));
  EXPECT_NEAR(rad2deg(w.hz), 270.0, 1e-9);
  EXPECT_NEAR(rad2deg(w.v), 45.0, 1e-9);
}

TEST(StationCheck, ObservedPointIsTheAimedPointAgain) {
  for (const Vec3& d : {Vec3(30, 40, 0), Vec3(0, -10, -10), Vec3(-5, 0, 5), Vec3(-12.3, 7.9, -3.2)}) {
    const Vec3 p = observed_point(kAxis, aim_at(kAxis, kAxis + d));
    EXPECT_NEAR((p - (kAxis + d)).norm(), 0, 1e-8) << d.transpose();
    EXPECT_NEAR(deviation_mm(kAxis, aim_at(kAxis, kAxis + d), kAxis + d), 0, 1e-5);
  }
  // Hz = 90 deg, V = 90 deg, 20 m: 20 m due East.
  const Vec3 east = observed_point(kAxis, {deg2rad(90), deg2rad(90), 20});
  EXPECT_NEAR((east - (kAxis + Vec3(20, 0, 0))).norm(), 0, 1e-9);
}

TEST(StationCheck, DeviationOfAMovedStationInMillimetres) {
  const Vec3 known = kAxis + Vec3(30, 40, 0);
  // 2 mm too long along the line of sight: 2 mm.
  auto m = aim_at(kAxis, known);
  m.slope_distance += 0.002;
  EXPECT_NEAR(deviation_mm(kAxis, m, known), 2.0, 1e-5);
  // Hz off by 10 arcsec at 50 m on the horizon: 50 m * 4.8481e-5 rad = 2.424 mm (chord).
  m = aim_at(kAxis, known);
  m.hz += arcsec2rad(10);
  EXPECT_NEAR(deviation_mm(kAxis, m, known), 2.4240684, 1e-5);
  // V off by 20 arcsec: 4.848 mm, now in height.
  m = aim_at(kAxis, known);
  m.v += arcsec2rad(20);
  EXPECT_NEAR(deviation_mm(kAxis, m, known), 4.8481368, 1e-5);
  EXPECT_LT(observed_point(kAxis, m).z(), known.z());
}
