#include "core/matching/bspline_image.hpp"

#include <cmath>

#include "core/common/strings.hpp"

namespace core::matching {

namespace {

const float kPole = float(std::sqrt(3.0) - 2.0);
constexpr float kGain = 6.0f;  // (1 - z)(1 - 1/z) for the cubic pole
constexpr int kHorizon = 12;   // |z|^12 < 1e-6: truncation of the causal initialisation

// In-place cubic B-spline prefilter of n samples spaced `stride` apart; the sample is a
// vector of `lanes` contiguous floats (lanes > 1 filters many columns at once, row-wise).
void prefilter(float* c, int n, size_t stride, int lanes) {
  const float z = kPole;
  auto at = [&](int k) { return c + size_t(k) * stride; };
  for (int k = 0; k < n; ++k)
    for (int l = 0; l < lanes; ++l) at(k)[l] *= kGain;
  if (n < 2) return;
  // causal initialisation (mirror boundary), truncated sum
  for (int l = 0; l < lanes; ++l) {
    float sum = at(0)[l], zk = z;
    for (int k = 1; k < std::min(n, kHorizon); ++k, zk *= z) sum += zk * at(k)[l];
    at(0)[l] = sum;
  }
  for (int k = 1; k < n; ++k)
    for (int l = 0; l < lanes; ++l) at(k)[l] += z * at(k - 1)[l];
  for (int l = 0; l < lanes; ++l)
    at(n - 1)[l] = z / (z * z - 1) * (at(n - 1)[l] + z * at(n - 2)[l]);
  for (int k = n - 2; k >= 0; --k)
    for (int l = 0; l < lanes; ++l) at(k)[l] = z * (at(k + 1)[l] - at(k)[l]);
}

}  // namespace

void BsplineImage::reserve(int max_width, int max_height) {
  buffer_.create(max_height, max_width, CV_32F);
}

Status<MatchError> BsplineImage::set(const cv::Mat& grey, WorkerPool& pool) {
  if (grey.type() != CV_8U || grey.cols > buffer_.cols || grey.rows > buffer_.rows || grey.cols < 4 ||
      grey.rows < 4)
    return fail(MatchError::BadInput,
                strprintf("image %dx%d type %d: B-spline needs CV_8U, 4x4 up to %dx%d", grey.cols,
                          grey.rows, grey.type(), buffer_.cols, buffer_.rows));
  coef_ = buffer_(cv::Rect(0, 0, grey.cols, grey.rows));
  try {
    grey.convertTo(coef_, CV_32F);
  } catch (const cv::Exception& e) {
    return fail(MatchError::OpenCv, strprintf("B-spline conversion: %s", e.what()));
  }
  const size_t step = coef_.step1();
  auto rows = [&](int, size_t b, size_t e) {
    for (size_t y = b; y < e; ++y) prefilter(coef_.ptr<float>(int(y)), coef_.cols, 1, 1);
  };
  pool.run(size_t(coef_.rows), rows);
  auto columns = [&](int, size_t b, size_t e) {  // a band of columns, filtered row-wise
    prefilter(coef_.ptr<float>(0) + b, coef_.rows, step, int(e - b));
  };
  pool.run(size_t(coef_.cols), columns);
  data_ = coef_.ptr<float>(0);
  step_ = step;
  return {};
}

float BsplineImage::value(double x, double y) const {
  const int ix = int(x), iy = int(y);  // floor: interior() keeps x, y >= 1
  float wx[4][kLanes], wy[4][kLanes];
  weights(float(x - ix), wx, 0);
  weights(float(y - iy), wy, 0);
  return taps(ix, iy, wx, wy, 0);
}

void BsplineImage::values(int x0, int y0, float ox, float oy, float ax, float ay, const float* dx, int n,
                          float* out) const {
  for (int k = 0; k < n; k += kLanes) {
    int ix[kLanes], iy[kLanes];
    float wx[4][kLanes], wy[4][kLanes];
    for (int l = 0; l < kLanes; ++l) {
      const float x = ox + ax * dx[k + l], y = oy + ay * dx[k + l];
      ix[l] = floor_int(x);
      iy[l] = floor_int(y);
      weights(x - float(ix[l]), wx, l);
      weights(y - float(iy[l]), wy, l);
    }
    for (int l = 0; l < kLanes; ++l) out[k + l] = taps(x0 + ix[l], y0 + iy[l], wx, wy, l);
  }
}

}  // namespace core::matching
