#include "core/matching/subpixel_refiner.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/strings.hpp"

namespace core::matching {

namespace {

// Affine warp of the local subset coordinates as a 3x3 matrix:
// [[1 + ux, uy, u], [vx, 1 + vy, v], [0, 0, 1]] with p = (u, ux, uy, v, vx, vy).
using Warp = cv::Matx33d;

Warp to_warp(const cv::Vec<double, 6>& p) {
  return Warp(1 + p[1], p[2], p[0], p[4], 1 + p[5], p[3], 0, 0, 1);
}

cv::Vec<double, 6> from_warp(const Warp& w) {
  return {w(0, 2), w(0, 0) - 1, w(0, 1), w(1, 2), w(1, 0), w(1, 1) - 1};
}

}  // namespace

SubpixelRefiner::SubpixelRefiner(int subset_radius, int max_width, int max_height,
                                 size_t max_features, int threads, bool grow)
    : radius_(subset_radius),
      radii_{subset_radius, subset_radius + subset_radius / 2, 2 * subset_radius, 3 * subset_radius},
      levels_(grow ? kLevels : 1),
      subsets_(max_features) {
  ref_buf_.create(max_height, max_width, CV_8U);
  cur_.reserve(max_width, max_height);
  for (int level = 0; level < levels_; ++level) {
    const int side_l = side(level), stride_l = stride(level);
    dx_[level].assign(size_t(side_l) * size_t(stride_l), 0.f);
    for (int row = 0; row < side_l; ++row)
      for (int k = 0; k < side_l; ++k) dx_[level][size_t(row * stride_l + k)] = float(k - radii_[level]);
  }
  const size_t n = dx_[levels_ - 1].size();
  scratch_.assign(size_t(std::max(1, threads)), Scratch{std::vector<float>(n), std::vector<float>(n),
                                                        std::vector<float>(n), std::vector<float>(n)});
}

void SubpixelRefiner::load_subset(const Subset& s, float offset, Scratch& w) const {
  const int r = radii_[s.level], side_l = side(s.level), stride_l = stride(s.level);
  const ptrdiff_t step = ptrdiff_t(ref_.step);
  for (int row = 0; row < side_l; ++row) {
    const uchar* p = ref_.ptr<uchar>(s.centre.y - r + row) + s.centre.x - r;
    float* f = w.f.data() + row * stride_l;
    float* gx = w.gx.data() + row * stride_l;
    float* gy = w.gy.data() + row * stride_l;
    for (int k = side_l; k < stride_l; ++k) f[k] = gx[k] = gy[k] = 0;  // the pads (another level's layout before)
    for (int k = 0; k < side_l; ++k) {  // (I[-2] - 8 I[-1] + 8 I[+1] - I[+2]) / 12
      f[k] = float(p[k]) - offset;
      gx[k] = float(int(p[k - 2]) - 8 * int(p[k - 1]) + 8 * int(p[k + 1]) - int(p[k + 2])) * (1.f / 12);
      gy[k] = float(int(p[k - 2 * step]) - 8 * int(p[k - step]) + 8 * int(p[k + step]) - int(p[k + 2 * step])) *
              (1.f / 12);
    }
  }
}

bool SubpixelRefiner::prepare_level(Subset& s, Scratch& w) const {
  load_subset(s, 0.f, w);
  const int side_l = side(s.level), stride_l = stride(s.level), rad = radii_[s.level];
  const float* dxs = dx_[s.level].data();
  // H(a, b) = sum of g_a g_b m_a m_b over the subset, J = (fx, fx dx, fx dy, fy, fy dx, fy dy):
  // per gradient product (xx, xy, yy) the moments 1, dx, dy, dx^2, dx dy, dy^2, from per-row
  // sums of 1, dx, dx^2 (vectorised) weighted by the row's dy.
  enum { kOne, kDx, kDy, kDx2, kDxDy, kDy2 };
  double sum = 0, sum2 = 0, t[3][6] = {};
  for (int row = 0; row < side_l; ++row) {
    float a[11][kLanes] = {};
    for (int i = row * stride_l; i < (row + 1) * stride_l; i += kLanes)
      for (int l = 0; l < kLanes; ++l) {
        const int k = i + l;
        const float f = w.f[size_t(k)], fx = w.gx[size_t(k)], fy = w.gy[size_t(k)], dx = dxs[k];
        const float g[3] = {fx * fx, fx * fy, fy * fy};
        a[9][l] += f;
        a[10][l] += f * f;
        for (int q = 0; q < 3; ++q) {
          a[3 * q][l] += g[q];
          a[3 * q + 1][l] += g[q] * dx;
          a[3 * q + 2][l] += g[q] * dx * dx;
        }
      }
    double r[11] = {};
    for (int j = 0; j < 11; ++j)
      for (int l = 0; l < kLanes; ++l) r[j] += a[j][l];
    const double dy = row - rad;
    sum += r[9];
    sum2 += r[10];
    for (int q = 0; q < 3; ++q) {
      t[q][kOne] += r[3 * q];
      t[q][kDx] += r[3 * q + 1];
      t[q][kDy] += dy * r[3 * q];
      t[q][kDx2] += r[3 * q + 2];
      t[q][kDxDy] += dy * r[3 * q + 1];
      t[q][kDy2] += dy * dy * r[3 * q];
    }
  }
  static constexpr int kMoment[3][3] = {{kOne, kDx, kDy}, {kDx, kDx2, kDxDy}, {kDy, kDxDy, kDy2}};
  cv::Matx<double, 6, 6> h;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) h(a, b) = t[a / 3 + b / 3][kMoment[a % 3][b % 3]];
  const double n = double(side_l) * side_l;
  s.mean = float(sum / n);
  s.norm = float(std::sqrt(std::max(0.0, sum2 - sum * sum / n)));
  bool ok = false;
  s.h_inv = h.inv(cv::DECOMP_CHOLESKY, &ok);
  return ok && s.norm > 1e-3f;
}

void SubpixelRefiner::prepare_subset(Subset& s, Scratch& w) const {
  s.level = 0;
  s.valid = prepare_level(s, w);
  const double var = 2 * kAssumedNoiseDn * kAssumedNoiseDn, limit = kGrowAbovePx * kGrowAbovePx;
  while (s.valid && s.level + 1 < levels_ && var * std::max(s.h_inv(0, 0), s.h_inv(3, 3)) > limit) {
    const int r = radii_[s.level + 1] + 2;  // the larger subset and its gradients' taps inside the image
    if (s.centre.x < r || s.centre.y < r || s.centre.x >= ref_.cols - r || s.centre.y >= ref_.rows - r) break;
    Subset grown = s;
    ++grown.level;
    if (!prepare_level(grown, w)) break;
    s = grown;
  }
}

int SubpixelRefiner::shrink(int id, int thread) {
  Subset& s = subsets_[size_t(id)];
  if (s.level > 0) {
    --s.level;
    s.valid = prepare_level(s, scratch_[size_t(thread)]);
  }
  return radii_[s.level];
}

Status<MatchError> SubpixelRefiner::prepare_reference(const cv::Mat& grey,
                                                      const std::vector<cv::KeyPoint>& keypoints,
                                                      WorkerPool& pool) {
  if (grey.type() != CV_8U || grey.cols > ref_buf_.cols || grey.rows > ref_buf_.rows)
    return fail(MatchError::BadInput, strprintf("reference image %dx%d type %d: need CV_8U up to %dx%d",
                                                grey.cols, grey.rows, grey.type(), ref_buf_.cols,
                                                ref_buf_.rows));
  if (!subsets_.try_resize(keypoints.size()))
    return fail(MatchError::CapacityExceeded, strprintf("%zu reference features exceed the capacity %zu",
                                                        keypoints.size(), subsets_.capacity()));
  ref_ = ref_buf_(cv::Rect(0, 0, grey.cols, grey.rows));
  try {
    grey.copyTo(ref_);
  } catch (const cv::Exception& e) {
    return fail(MatchError::OpenCv, strprintf("reference copy: %s", e.what()));
  }
  const int b = border();
  for (size_t i = 0; i < keypoints.size(); ++i) {
    const cv::Point c(int(std::lround(keypoints[i].pt.x)), int(std::lround(keypoints[i].pt.y)));
    if (c.x < b || c.y < b || c.x >= grey.cols - b || c.y >= grey.rows - b)
      return fail(MatchError::BadInput, strprintf("reference feature %zu at (%d, %d) is closer than %d px "
                                                  "to the border", i, c.x, c.y, b));
    subsets_[i].centre = c;
  }
  auto body = [&](int thread, size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) prepare_subset(subsets_[i], scratch_[size_t(thread)]);
  };
  pool.run(subsets_.size(), body);
  return {};
}

Status<MatchError> SubpixelRefiner::set_current(const cv::Mat& grey, WorkerPool& pool) {
  return cur_.set(grey, pool);
}

bool SubpixelRefiner::refine(int id, double u0, double v0, int thread, Refinement& out) {
  return refine_subset(subsets_[size_t(id)], u0, v0, scratch_[size_t(thread)], out);
}

bool SubpixelRefiner::refine_smallest(int id, double u0, double v0, int thread, Refinement& out) {
  Subset s = subsets_[size_t(id)];
  if (s.level == 0) return false;  // refine() did this one
  s.level = 0;
  Scratch& w = scratch_[size_t(thread)];
  return prepare_level(s, w) && refine_subset(s, u0, v0, w, out);
}

bool SubpixelRefiner::refine_subset(const Subset& s, double u0, double v0, Scratch& w, Refinement& out) const {
  if (!s.valid) return false;
  const int r = radii_[s.level], side = this->side(s.level), stride = this->stride(s.level);
  const size_t total = size_t(side) * size_t(stride);
  const double n = double(side) * side;
  load_subset(s, s.mean, w);
  const float* f = w.f.data();
  const float* fx = w.gx.data();
  const float* fy = w.gy.data();
  const float* dxs = dx_[s.level].data();
  float* g = w.g.data();
  cv::Vec<double, 6> p(u0, 0, 0, v0, 0, 0);
  for (int it = 1; it <= kMaxIterations; ++it) {
    const Warp wp = to_warp(p);
    // The warped subset is a parallelogram: inside the image if its corners are.
    for (int cy = -r; cy <= r; cy += 2 * r)
      for (int cx = -r; cx <= r; cx += 2 * r)
        if (!cur_.interior(s.centre.x + wp(0, 0) * cx + wp(0, 1) * cy + wp(0, 2),
                           s.centre.y + wp(1, 0) * cx + wp(1, 1) * cy + wp(1, 2)))
          return false;
    // warped current subset, as float offsets from the integer centre; pads 0
    const float ax = float(wp(0, 0)), ay = float(wp(1, 0));
    for (int row = 0; row < side; ++row) {
      const double dy = row - r;
      const float ox = float(wp(0, 1) * dy + wp(0, 2)), oy = float(wp(1, 1) * dy + wp(1, 2));
      float* gr = g + row * stride;  // the pads' dx = 0 lies inside the subset
      cur_.values(s.centre.x, s.centre.y, ox, oy, ax, ay, dxs, stride, gr);
      for (int k = side; k < stride; ++k) gr[k] = 0;
    }
    float sum[kLanes] = {}, sum2[kLanes] = {};
    for (size_t i = 0; i < total; i += kLanes)
      for (int l = 0; l < kLanes; ++l) {
        sum[l] += g[i + l];
        sum2[l] += g[i + l] * g[i + l];
      }
    double gsum = 0, gsum2 = 0;
    for (int l = 0; l < kLanes; ++l) gsum += sum[l], gsum2 += sum2[l];
    const double gmean = gsum / n;
    const double gnorm = std::sqrt(std::max(0.0, gsum2 - gsum * gsum / n));
    if (gnorm < 1e-3) return false;
    const float gm = float(gmean), scale = float(s.norm / gnorm);
    for (int row = 0; row < side; ++row)  // pads: centred value 0, so no residual
      for (int k = side; k < stride; ++k) g[row * stride + k] = gm;
    // residual e = f - scale g (both centred) and b = sum of J^T e, J = (fx, fx dx, fx dy, fy, fy dx, fy dy)
    float cross[kLanes] = {}, ee[kLanes] = {}, bx[kLanes] = {}, bxdx[kLanes] = {}, bxdy[kLanes] = {},
          by[kLanes] = {}, bydx[kLanes] = {}, bydy[kLanes] = {};
    for (int row = 0; row < side; ++row) {
      const float dy = float(row - r);
      for (int i = row * stride; i < (row + 1) * stride; i += kLanes)
        for (int l = 0; l < kLanes; ++l) {
          const int k = i + l;
          const float fc = f[k], gc = g[k] - gm, e = fc - scale * gc;
          cross[l] += fc * gc;
          ee[l] += e * e;
          const float ex = fx[k] * e, ey = fy[k] * e;
          bx[l] += ex;
          bxdx[l] += ex * dxs[k];
          bxdy[l] += ex * dy;
          by[l] += ey;
          bydx[l] += ey * dxs[k];
          bydy[l] += ey * dy;
        }
    }
    cv::Vec<double, 6> b = cv::Vec<double, 6>::all(0);
    double cross_sum = 0, ee_sum = 0;
    for (int l = 0; l < kLanes; ++l) {
      cross_sum += cross[l];
      ee_sum += ee[l];
      b[0] += bx[l];
      b[1] += bxdx[l];
      b[2] += bxdy[l];
      b[3] += by[l];
      b[4] += bydx[l];
      b[5] += bydy[l];
    }
    const cv::Vec<double, 6> dp = -(s.h_inv * b);
    p = from_warp(wp * to_warp(dp).inv());
    const double step = std::sqrt(dp[0] * dp[0] + dp[3] * dp[3] +
                                  r * r * (dp[1] * dp[1] + dp[2] * dp[2] + dp[4] * dp[4] + dp[5] * dp[5]));
    if (step < kConvergencePx) {
      // Residual variance, reference grey units. The Gauss-Newton covariance var * H^-1
      // assumes independent residuals. What is left after a good fit on a real image
      // (aliasing, interpolation, JPEG blocks, a texture that changed) is spatially
      // correlated; where the gradients are smooth too (a coarse texture) the position is
      // then less certain than var * H^-1 says. The variance of u (v) is inflated by the
      // lag-1 terms of its score fx * e (fy * e) over its lag-0 term: the ratio of a
      // lag-1 sandwich (Newey-West) estimate to the white-noise one, at least 1.
      const double var = ee_sum / (n - 6);
      double su0 = 0, su1 = 0, sv0 = 0, sv1 = 0;
      for (int row = 0; row < side; ++row) {
        const int o = row * stride;
        for (int k = 0; k < side; ++k) {
          const double e = double(f[o + k]) - scale * (double(g[o + k]) - gm);
          const double qu = fx[o + k] * e, qv = fy[o + k] * e;
          su0 += qu * qu;
          sv0 += qv * qv;
          if (k + 1 < side) {
            const double e1 = double(f[o + k + 1]) - scale * (double(g[o + k + 1]) - gm);
            su1 += qu * fx[o + k + 1] * e1;
            sv1 += qv * fy[o + k + 1] * e1;
          }
          if (row + 1 < side) {
            const double e1 = double(f[o + stride + k]) - scale * (double(g[o + stride + k]) - gm);
            su1 += qu * fx[o + stride + k] * e1;
            sv1 += qv * fy[o + stride + k] * e1;
          }
        }
      }
      const double inflate_u = su0 > 0 ? std::clamp(1 + 2 * su1 / su0, 1.0, kMaxVarianceInflation) : 1.0;
      const double inflate_v = sv0 > 0 ? std::clamp(1 + 2 * sv1 / sv0, 1.0, kMaxVarianceInflation) : 1.0;
      out.u = p[0];
      out.v = p[3];
      out.affine[0] = float(p[1]);
      out.affine[1] = float(p[2]);
      out.affine[2] = float(p[4]);
      out.affine[3] = float(p[5]);
      out.zncc = cross_sum / (double(s.norm) * gnorm);
      out.sigma_u = std::sqrt(var * inflate_u * s.h_inv(0, 0));
      out.sigma_v = std::sqrt(var * inflate_v * s.h_inv(3, 3));
      out.iterations = it;
      return true;
    }
  }
  return false;
}

}  // namespace core::matching
