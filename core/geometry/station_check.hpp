#pragma once
// The station check's geometry: a total station set up over a known point aims at control
// points of known world coordinates and measures them (Hz, V, slope distance); each
// measured point, turned back into E/N/H, is compared with the known one. The angle
// conventions are the contract's (angles.hpp): Hz clockwise from North, V from the zenith.
// The instrument's axis is the station mark plus the instrument height.
#include "core/geometry/angles.hpp"

namespace core::geometry {

// One polar observation from the instrument's axis: Hz in [0, 2 pi), V in [0, pi]
// (radians), slope distance in metres.
struct PolarObservation {
  double hz = 0;
  double v = 0;
  double slope_distance = 0;
};

// Where to aim at `target` from `axis` (the slope distance is the 3D distance).
PolarObservation aim_at(const Vec3& axis, const Vec3& target);

// The world point (E, N, H) an observation from `axis` hits:
// axis + slope_distance * (sin V sin Hz, sin V cos Hz, cos V).
Vec3 observed_point(const Vec3& axis, const PolarObservation& m);

// The 3D distance in millimetres between the observed point and the known one.
double deviation_mm(const Vec3& axis, const PolarObservation& m, const Vec3& known);

}  // namespace core::geometry
