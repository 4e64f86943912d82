#pragma once
// The median of a few values, reordering them (std::nth_element; no allocation): the
// neighbourhood medians of the consistency filter and of core::pipeline::WarpCheck.
#include <algorithm>

namespace core::matching {

inline float median_in_place(float* v, int n) {
  std::nth_element(v, v + n / 2, v + n);
  const float hi = v[n / 2];
  if (n % 2) return hi;
  return 0.5f * (hi + *std::max_element(v, v + n / 2));
}

}  // namespace core::matching
