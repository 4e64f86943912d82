#include "core/matching/consistency_filter.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "core/matching/median_in_place.hpp"

namespace core::matching {

namespace {
constexpr int kMaxK = 32;
constexpr float kMinCell = 4;
constexpr size_t kMinMatches = 4;  // a match and at least three neighbours
}  // namespace

ConsistencyFilter::ConsistencyFilter(const MatcherConfig& cfg, int max_width, int max_height)
    : k_(std::clamp(cfg.consistency_k, 1, kMaxK)),
      tol_(float(cfg.consistency_px)),
      width_(max_width),
      height_(max_height) {
  grid_.reserve(max_width, max_height, kMinCell, size_t(cfg.max_features));
  keep_.reserve(size_t(cfg.max_features));
}

void ConsistencyFilter::mark(const BoundedVector<Candidate>& c) {
  const size_t n = c.size();
  keep_.assign(n, 0);
  if (n < kMinMatches) return;  // too few matches to judge consistency: none is trusted
  // Cells holding about k points on average.
  const float cell = std::max(kMinCell, std::sqrt(float(width_) * float(height_) * float(k_) / float(n)));
  // n <= the grid's capacity: candidates are bounded by max_features as the grid is.
  [[maybe_unused]] const bool built = grid_.build(n, cell, [&](size_t i) { return c[i].ref_pt; });
  assert(built);
  int idx[kMaxK];
  float du[kMaxK], dv[kMaxK];
  for (size_t i = 0; i < n; ++i) {
    const int found = grid_.nearest(c[i].ref_pt, k_, int(i), idx);
    for (int j = 0; j < found; ++j) {
      const Candidate& n = c[size_t(idx[j])];
      du[j] = n.cur_pt.x - n.ref_pt.x - n.pred_shift.x;
      dv[j] = n.cur_pt.y - n.ref_pt.y - n.pred_shift.y;
    }
    const float eu = c[i].cur_pt.x - c[i].ref_pt.x - c[i].pred_shift.x - median_in_place(du, found);
    const float ev = c[i].cur_pt.y - c[i].ref_pt.y - c[i].pred_shift.y - median_in_place(dv, found);
    keep_[i] = eu * eu + ev * ev <= tol_ * tol_;
  }
}

void ConsistencyFilter::apply(BoundedVector<Candidate>& c) {
  for (int pass = 0; pass < 2; ++pass) {
    mark(c);
    size_t i = 0;
    c.retain([&](const Candidate&) { return keep_[i++] != 0; });
  }
}

}  // namespace core::matching
