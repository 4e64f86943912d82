#include "core/geometry/station_check.hpp"

#include <cmath>

namespace core::geometry {

PolarObservation aim_at(const Vec3& axis, const Vec3& target) {
  const double de = target.x() - axis.x(), dn = target.y() - axis.y(), dh = target.z() - axis.z();
  const double horiz = std::hypot(de, dn);
  PolarObservation aim{std::atan2(de, dn), std::atan2(horiz, dh), std::hypot(horiz, dh)};
  if (aim.hz < 0) aim.hz += 2 * kPi;
  return aim;
}

Vec3 observed_point(const Vec3& axis, const PolarObservation& m) {
  const double sd = m.slope_distance, s = std::sin(m.v);
  return {axis.x() + sd * s * std::sin(m.hz), axis.y() + sd * s * std::cos(m.hz), axis.z() + sd * std::cos(m.v)};
}

double deviation_mm(const Vec3& axis, const PolarObservation& m, const Vec3& known) {
  const Vec3 p = observed_point(axis, m);
  const double de = p.x() - known.x(), dn = p.y() - known.y(), dh = p.z() - known.z();
  return 1000.0 * std::sqrt(de * de + dn * dn + dh * dh);
}

}  // namespace core::geometry
