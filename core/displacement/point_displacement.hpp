#pragma once
// One feature's 3D displacement between the reference and the current epoch, with its
// propagated covariance and significance test.
#include <Eigen/Core>

#include "core/analysis/hypothesis_tests.hpp"
#include "core/displacement/surface_point.hpp"

namespace core::displacement {

// Why a reported point's error model is known to be weak (the contract's `flag` column).
// The values are the contract's vocabulary (docs/contract.md). EpochProcessor sets Warp (its
// other integrity checks reject: a subset over a depth edge is not reported); the
// evaluation tools count flagged rows.
enum class PointFlag : unsigned char {
  None,
  WeakMatch,       // "weak_match": the refined subset's ZNSSD residual is large (ZNCC low)
  IllConditioned,  // "ill_conditioned": the refinement's position is poorly determined
  NearEdge,        // "near_edge": a depth edge lies just outside the subset
  Warp,            // "warp": the subset's fitted warp disagrees with its neighbours' (its sigma includes that)
};
// The column value: "" for None.
const char* to_string(PointFlag f);

struct PointDisplacement {
  int id = 0;
  double ref_u = 0, ref_v = 0, cur_u = 0, cur_v = 0;
  Eigen::Vector3d ref_world = Eigen::Vector3d::Zero();  // x, y, h (m)
  Eigen::Vector3d cur_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_mm = Eigen::Vector3d::Zero();       // current - reference (mm)
  double d2d_mm = 0;                                     // horizontal length
  double d3d_mm = 0;
  Eigen::Matrix3d cov_mm2 = Eigen::Matrix3d::Zero();
  double sigma_dh_mm = 0;
  analysis::PointTest test;
  double zncc = 0;
  double sigma_u = 0, sigma_v = 0;          // 1-sigma of cur_u / cur_v (px), the match's
  float affine[4] = {0, 0, 0, 0};           // the match's subset warp: du/dx du/dy dv/dx dv/dy
  int ref_support = 0, cur_support = 0;                  // scan points in the D fits
  PointFlag flag = PointFlag::None;
};

// Combines the two surface points. The camera centres are world coordinates; the difference
// is formed as (C_cur - C_ref) + (offset_cur - offset_ref) so national-grid coordinates keep
// sub-micrometre precision.
PointDisplacement make_displacement(const Eigen::Vector3d& ref_center, const SurfacePoint& ref,
                                    const Eigen::Vector3d& cur_center, const SurfacePoint& cur,
                                    double alpha);

}  // namespace core::displacement
