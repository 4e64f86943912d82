#pragma once
// The projected scan points of one epoch, bucketed into square cells of the image (CSR:
// per-cell counts, their prefix sums, and the points copied in cell order), so that the
// points near an image location are found by visiting a few cells instead of the whole scan.
// keep_nearest() then keeps per pixel only the nearest point (occlusion) with a z-buffer of
// one cell at a time, not of the whole image (20 MB at 5 MP).
// All buffers are reserved once (reserve()); nothing else allocates.
#include <cstddef>

#include "core/common/bounded_vector.hpp"

namespace core::fusion {

// One scan point as the camera sees it (no initialisers: scratch arrays of them stay cheap).
struct ScanPoint {
  float u, v;     // pixel (column, row)
  float range;    // |offset|, metres: distance from the camera centre
  float x, y, z;  // offset from the camera centre, world axes, metres
};

class ScanGrid {
 public:
  // Start-up only: capacity for an image of up to max_width x max_height and max_points.
  void reserve(int max_width, int max_height, int cell_px, size_t max_points);

  // Counting sort of the points into the cells of a width x height image (a point's cell is
  // that of its pixel, (u, v) rounded) in two passes over the same points, so that they need
  // no staging copy: start(), count() each, then place() each in the same order. The caller
  // has checked their number and the image size against the reserved capacities.
  void start(int width, int height);
  void count(const ScanPoint& p) { ++start_[size_t(cell_of(p)) + 1]; }
  void place(const ScanPoint& p);
  // Keeps in every cell the nearest point (smallest range, the first of equals) of each
  // pixel, in their order; returns the points kept. Pixel of a point: (u, v) rounded,
  // clamped to the width x height image of start().
  size_t keep_nearest();

  int cell_px() const { return cell_px_; }
  int cells_x() const { return cells_x_; }
  int cells_y() const { return cells_y_; }
  // Cell column / row holding pixel coordinate u / v, clamped to the grid.
  int cell_col(double u) const { return clamp_cell(u, cells_x_); }
  int cell_row(double v) const { return clamp_cell(v, cells_y_); }
  const ScanPoint* cell_begin(int cx, int cy) const { return sorted_.data() + start_[cy * cells_x_ + cx]; }
  const ScanPoint* cell_end(int cx, int cy) const { return sorted_.data() + start_[cy * cells_x_ + cx + 1]; }
  size_t size() const { return sorted_.size(); }
  const ScanPoint* points() const { return sorted_.data(); }  // size() points, in cell order
  // Number of cells holding at least one point.
  size_t occupied_cells() const { return occupied_; }

 private:
  int clamp_cell(double p, int cells) const;
  static int pixel(float p, int size);  // pixel column / row of a point, clamped to the image
  void offsets();  // the counts become the cells' start offsets
  int cell_of(const ScanPoint& p) const {
    return pixel(p.v, height_) / cell_px_ * cells_x_ + pixel(p.u, width_) / cell_px_;
  }

  int cell_px_ = 8;
  int width_ = 0, height_ = 0;
  int cells_x_ = 0, cells_y_ = 0;
  size_t occupied_ = 0;
  BoundedVector<int> start_;  // prefix sums of the counts, cells + 1 entries
  BoundedVector<int> fill_;   // per-cell write position during place()
  bool placing_ = false;      // offsets() done
  BoundedVector<ScanPoint> sorted_;
  BoundedVector<int> nearest_;  // keep_nearest(): per pixel of one cell, index into sorted_ or -1
};

}  // namespace core::fusion
