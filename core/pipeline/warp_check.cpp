#include "core/pipeline/warp_check.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "core/matching/median_in_place.hpp"

namespace core::pipeline {

using matching::median_in_place;

namespace {
constexpr float kMinCell = 4;
}  // namespace

WarpCheck::WarpCheck(int max_width, int max_height, size_t max_matches) : width_(max_width), height_(max_height) {
  grid_.reserve(max_width, max_height, kMinCell, max_matches);
  deviation_.reserve(max_matches);
}

void WarpCheck::run(std::span<const matching::Match> matches, std::span<const double> d, double gap_m) {
  const size_t n = matches.size();
  assert(d.size() >= n);
  deviation_.assign(n, NAN);  // n <= the reserved capacity: no allocation
  if (n < size_t(kMinNeighbours) + 1) return;
  const float cell = std::max(kMinCell, std::sqrt(float(width_) * float(height_) * float(kNeighbours) / float(n)));
  auto at = [&](size_t i) {
    return cv::Point2f(float(std::clamp(matches[i].ref_u, 0.0, double(width_ - 1))),
                       float(std::clamp(matches[i].ref_v, 0.0, double(height_ - 1))));
  };
  [[maybe_unused]] const bool built = grid_.build(n, cell, at);
  assert(built);
  int idx[kNeighbours];
  float terms[4][kNeighbours];
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(d[i])) continue;
    const int found = grid_.nearest(at(i), kNeighbours, int(i), idx);
    int same = 0;
    for (int j = 0; j < found; ++j) {
      const size_t o = size_t(idx[j]);
      if (!(std::abs(d[o] - d[i]) <= gap_m)) continue;
      for (int t = 0; t < 4; ++t) terms[t][same] = matches[o].affine[t];
      ++same;
    }
    if (same < kMinNeighbours) continue;
    float dev2 = 0;
    for (int t = 0; t < 4; ++t) {
      const float e = matches[i].affine[t] - median_in_place(terms[t], same);
      dev2 += e * e;
    }
    deviation_[i] = std::sqrt(dev2);
  }
}

}  // namespace core::pipeline
