#pragma once
// WarpCheck: whether a match's fitted subset warp is the structure's. A subset's affine terms
// (du/dx du/dy dv/dx dv/dy) follow the surface's strain and rotation, which vary smoothly
// over neighbouring matches on the same surface. Where the texture leaves the warp weakly
// determined (a subset whose texture is one round dot: any rotation about the dot fits), the
// refinement can settle on a rotation or shear that no neighbour shares; the subset centre's
// position then moves with it by up to the warp error times the subset's radius, far beyond
// what the Gauss-Newton sigma says (docs/precision.md: the static wall's rows 5-13 sigma off
// had rotations of 0.04-0.16 rad at ZNCC > 0.99).
// deviation(i): the Frobenius norm of match i's affine terms minus the component-wise median
// of its k nearest matches (reference positions) on the same surface (reference D within the
// edge gap); NaN when fewer than kMinNeighbours such neighbours exist or the match has no D.
// All buffers are reserved at construction (the per-epoch path does not allocate).
#include <span>
#include <vector>

#include "core/matching/matching.hpp"
#include "core/matching/spatial_grid.hpp"

namespace core::pipeline {

class WarpCheck {
 public:
  static constexpr int kNeighbours = 12;     // nearest matches looked at
  static constexpr int kMinNeighbours = 4;   // of them on the same surface, to judge

  WarpCheck(int max_width, int max_height, size_t max_matches);

  // d[i]: reference D (m) of match i, NaN without one; gap_m: the range gap between surfaces.
  void run(std::span<const matching::Match> matches, std::span<const double> d, double gap_m);
  float deviation(size_t i) const { return deviation_[i]; }

 private:
  int width_, height_;
  matching::SpatialGrid grid_;
  std::vector<float> deviation_;
};

}  // namespace core::pipeline
