#pragma once
// BsplineImage: cubic B-spline interpolation of an 8-bit image. set() converts the image
// once to float and prefilters it into B-spline coefficients (Unser's recursive filter,
// pole sqrt(3) - 2, mirror boundaries), then value() is a 4x4 tap sum at any sub-pixel
// location. The interpolant passes through the pixel values and has far less phase bias
// than cubic convolution: the sub-pixel refinement measures displacements of 0.01 px.
#include <opencv2/core.hpp>

#include "core/matching/matching.hpp"
#include "core/matching/worker_pool.hpp"

namespace core::matching {

class BsplineImage {
 public:
  void reserve(int max_width, int max_height);  // start-up: the coefficient buffer

  // grey: CV_8U, within the reserved size. Rows and columns are split across the pool.
  Status<MatchError> set(const cv::Mat& grey, WorkerPool& pool);

  int cols() const { return coef_.cols; }
  int rows() const { return coef_.rows; }
  // True if value() may be evaluated at (x, y): its 4x4 taps lie inside the image.
  bool interior(double x, double y) const {
    return x >= 1 && y >= 1 && x < coef_.cols - 2 && y < coef_.rows - 2;
  }
  // Interpolated grey value at (x, y); requires interior(x, y).
  float value(double x, double y) const;
  // Values along a row of an affinely warped subset, as float offsets from the integer
  // (x0, y0): out[k] = value(x0 + ox + ax dx[k], y0 + oy + ay dx[k]) for k in [0, n), n a
  // multiple of kLanes; every location must be interior(). The sub-pixel refinement's inner
  // loop: the weights are computed kLanes at a time (vectorised), the taps gathered; float
  // keeps ~1e-6 px on offsets of tens of pixels.
  static constexpr int kLanes = 4;
  void values(int x0, int y0, float ox, float oy, float ax, float ay, const float* dx, int n, float* out) const;

 private:
  // 4x4 tap sum around the integer (ix, iy) with 6x the weights of wx, wy (column l)
  float taps(int ix, int iy, const float (&wx)[4][kLanes], const float (&wy)[4][kLanes], int l) const {
    const float* p0 = data_ + (size_t(iy) - 1) * step_ + size_t(ix) - 1;
    const float* p1 = p0 + step_;
    const float* p2 = p1 + step_;
    const float* p3 = p2 + step_;
    float col[4];  // vertical pass first: 4 contiguous columns at once (one vector)
    for (int c = 0; c < 4; ++c) col[c] = wy[0][l] * p0[c] + wy[1][l] * p1[c] + wy[2][l] * p2[c] + wy[3][l] * p3[c];
    return (wx[0][l] * col[0] + wx[1][l] * col[1] + wx[2][l] * col[2] + wx[3][l] * col[3]) * (1.f / 36);
  }
  static int floor_int(float x) {  // without a libm call
    const int i = int(x);
    return i - (float(i) > x);
  }
  // 6x the cubic B-spline weights of the 4 taps at fraction t, into column l of w
  static void weights(float t, float (&w)[4][kLanes], int l) {
    const float t2 = t * t, t3 = t2 * t, s = 1 - t;
    w[0][l] = s * s * s;
    w[1][l] = 4 - 6 * t2 + 3 * t3;
    w[2][l] = 1 + 3 * t + 3 * t2 - 3 * t3;
    w[3][l] = t3;
  }

  cv::Mat buffer_;  // reserved max_height x max_width CV_32F
  cv::Mat coef_;    // the image-sized view of buffer_
  const float* data_ = nullptr;  // coef_'s first row and its row step in floats
  size_t step_ = 0;
};

}  // namespace core::matching
