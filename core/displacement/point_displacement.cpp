#include "core/displacement/point_displacement.hpp"

#include <cmath>

namespace core::displacement {

const char* to_string(PointFlag f) {
  switch (f) {
    case PointFlag::None: return "";
    case PointFlag::WeakMatch: return "weak_match";
    case PointFlag::IllConditioned: return "ill_conditioned";
    case PointFlag::NearEdge: return "near_edge";
    case PointFlag::Warp: return "warp";
  }
  return "?";
}

PointDisplacement make_displacement(const Eigen::Vector3d& ref_center, const SurfacePoint& ref,
                                    const Eigen::Vector3d& cur_center, const SurfacePoint& cur,
                                    double alpha) {
  PointDisplacement p;
  p.ref_world = ref_center + ref.offset;
  p.cur_world = cur_center + cur.offset;
  const Eigen::Vector3d d_m = (cur_center - ref_center) + (cur.offset - ref.offset);
  p.d_mm = d_m * 1e3;
  p.d2d_mm = std::hypot(p.d_mm.x(), p.d_mm.y());
  p.d3d_mm = p.d_mm.norm();
  // independent scans and an independent match: the covariances add
  p.cov_mm2 = (ref.cov + cur.cov) * 1e6;
  p.sigma_dh_mm = std::sqrt(p.cov_mm2(2, 2));
  p.test = analysis::test_displacement(p.d_mm, p.cov_mm2, alpha);
  return p;
}

}  // namespace core::displacement
