#include "core/fusion/scan_grid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace core::fusion {

void ScanGrid::reserve(int max_width, int max_height, int cell_px, size_t max_points) {
  assert(cell_px > 0 && max_width > 0 && max_height > 0);
  cell_px_ = cell_px;
  const size_t cells = size_t((max_width + cell_px - 1) / cell_px) * size_t((max_height + cell_px - 1) / cell_px);
  start_.reserve(cells + 1);
  fill_.reserve(cells);
  sorted_.reserve(max_points);
  nearest_.reserve(size_t(cell_px) * size_t(cell_px));
  (void)nearest_.try_resize(nearest_.capacity());
}

int ScanGrid::pixel(float p, int size) { return std::clamp(int(std::floor(p + 0.5f)), 0, size - 1); }

int ScanGrid::clamp_cell(double p, int cells) const {
  // Pixel centres are at integers, pixel k covers [k - 0.5, k + 0.5).
  const int c = int(std::floor((p + 0.5) / cell_px_));
  return std::clamp(c, 0, cells - 1);
}

void ScanGrid::start(int width, int height) {
  width_ = width;
  height_ = height;
  cells_x_ = (width + cell_px_ - 1) / cell_px_;
  cells_y_ = (height + cell_px_ - 1) / cell_px_;
  const size_t cells = size_t(cells_x_) * size_t(cells_y_);
  [[maybe_unused]] const bool fits = start_.try_resize(cells + 1) && fill_.try_resize(cells);
  assert(fits && "ScanGrid::start beyond the reserved capacity");
  std::fill(start_.begin(), start_.end(), 0);
  placing_ = false;
}

void ScanGrid::offsets() {
  const size_t cells = fill_.size();
  occupied_ = 0;
  for (size_t c = 0; c < cells; ++c) {
    occupied_ += start_[c + 1] > 0;
    start_[c + 1] += start_[c];
    fill_[c] = start_[c];
  }
  [[maybe_unused]] const bool fits = sorted_.try_resize(size_t(start_[cells]));
  assert(fits && "ScanGrid: more points than reserved");
  placing_ = true;
}

void ScanGrid::place(const ScanPoint& p) {
  if (!placing_) offsets();
  sorted_[size_t(fill_[size_t(cell_of(p))]++)] = p;
}

size_t ScanGrid::keep_nearest() {
  if (!placing_) offsets();  // no point placed
  const size_t cells = size_t(cells_x_) * size_t(cells_y_);
  std::fill(nearest_.begin(), nearest_.end(), -1);
  size_t kept = 0;
  int begin = start_[0];
  for (size_t c = 0; c < cells; ++c) {
    const int end = start_[c + 1];
    const int x0 = int(c % size_t(cells_x_)) * cell_px_, y0 = int(c / size_t(cells_x_)) * cell_px_;
    auto slot = [&](const ScanPoint& p) -> int& {
      const int lx = pixel(p.u, width_) - x0, ly = pixel(p.v, height_) - y0;
      assert(lx >= 0 && ly >= 0 && lx < cell_px_ && ly < cell_px_);
      return nearest_[size_t(ly * cell_px_ + lx)];
    };
    for (int i = begin; i < end; ++i) {
      int& best = slot(sorted_[size_t(i)]);
      if (best < 0 || sorted_[size_t(i)].range < sorted_[size_t(best)].range) best = i;
    }
    // compact in place (a kept point only moves down), clearing the cell's z-buffer
    start_[c] = int(kept);
    for (int i = begin; i < end; ++i) {
      int& best = slot(sorted_[size_t(i)]);
      if (best != i) continue;
      best = -1;
      sorted_[kept++] = sorted_[size_t(i)];
    }
    begin = end;
  }
  start_[cells] = int(kept);
  (void)sorted_.try_resize(kept);
  return kept;
}

}  // namespace core::fusion
