#include "core/fusion/depth_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "core/common/opencv_scope.hpp"
#include "core/common/strings.hpp"
#include "core/fusion/neighbourhood.hpp"
#include "core/fusion/plane_fit.hpp"

namespace core::fusion {

namespace {

// dense(): a pixel whose D from its cell's plane is this much less certain than at the
// plane's best point (it lies near the edge of the cell's support) gets a fit of its own.
constexpr double kMaxLeverGain = 1.5;

int pixel_index(const ScanPoint& p, int width, int height) {
  const int u = std::clamp(int(std::floor(p.u + 0.5f)), 0, width - 1);
  const int v = std::clamp(int(std::floor(p.v + 0.5f)), 0, height - 1);
  return v * width + u;
}

// The point as the camera sees it; false if it is behind the camera or outside the image.
// One out-of-line function for both passes of build(): they must agree to the last bit.
[[gnu::noinline]] bool project_point(const geometry::Camera& camera, const Eigen::Vector3d& base,
                                     const Eigen::Vector3f& p, ScanPoint& out) {
  const Eigen::Vector3d off = base + p.cast<double>();
  geometry::Pixel px;
  if (!camera.project_offset(off, px) || !camera.inside(px)) return false;
  out = ScanPoint{float(px.u), float(px.v), float(off.norm()), float(off.x()), float(off.y()), float(off.z())};
  return true;
}

// The front-most surface that encloses (u, v), or -1.
int choose_surface(const Neighbourhood& nb, double u, double v, double margin) {
  for (int s = 0; s < nb.surfaces(); ++s)
    if (nb.surrounds(s, u, v, margin)) return s;
  return -1;
}

}  // namespace

DepthFusion::DepthFusion(const FusionConfig& cfg, const FusionCapacities& cap) : cfg_(cfg), cap_(cap) {
  grid_.reserve(cap.max_width, cap.max_height, cfg.cell_px, cap.max_points);
  roi_buf_.create(cap.max_height, cap.max_width, CV_8U);
  tmp_buf_.create(cap.max_height, cap.max_width, CV_8U);
}

size_t DepthFusion::projected_points() const { return grid_.size(); }

Status<FusionError> DepthFusion::build(const geometry::Camera& camera, const io::PointCloud& cloud) {
  roi_ = cv::Mat();  // until this build succeeds, sample() and dense() see no coverage
  const int w = camera.width(), h = camera.height();
  if (w <= 0 || h <= 0 || w > cap_.max_width || h > cap_.max_height)
    return fail(FusionError::CapacityExceeded, strprintf("image %dx%d exceeds the reserved %dx%d", w, h,
                                                         cap_.max_width, cap_.max_height));
  if (cloud.points.size() > cap_.max_points)
    return fail(FusionError::CapacityExceeded, strprintf("scan of %zu points exceeds the reserved %zu",
                                                         cloud.points.size(), cap_.max_points));
  camera_ = camera;

  // Project every point (twice: the grid's counting sort then needs no staging copy of the
  // projected points), sort them into cells, keep the nearest of each pixel.
  const Eigen::Vector3d base = cloud.origin - camera.center();
  ScanPoint sp;
  grid_.start(w, h);
  for (const Eigen::Vector3f& p : cloud.points)
    if (project_point(camera, base, p, sp)) grid_.count(sp);
  for (const Eigen::Vector3f& p : cloud.points)
    if (project_point(camera, base, p, sp)) grid_.place(sp);
  const size_t kept = grid_.keep_nearest();
  spacing_px_ = 0;
  if (kept == 0)
    return fail(FusionError::NoCoverage,
                strprintf("scan covers none of the image (%zu points, none in front of the camera within %dx%d)",
                          cloud.points.size(), w, h));
  mark_roi(kept);
  return {};
}

void DepthFusion::mark_roi(size_t kept) {
  roi_ = cv::Mat(camera_.height(), camera_.width(), CV_8U, roi_buf_.data);
  tmp_ = cv::Mat(camera_.height(), camera_.width(), CV_8U, tmp_buf_.data);
  {
    const OpenCvScope cv_scope;
    roi_.setTo(0);
  }
  const double cell_area = double(grid_.cell_px()) * grid_.cell_px();
  spacing_px_ = std::sqrt(double(grid_.occupied_cells()) * cell_area / double(kept));
  for (size_t i = 0; i < kept; ++i) roi_.data[pixel_index(grid_.points()[i], roi_.cols, roi_.rows)] = 255;
  // Closing fills the space between neighbouring points, opening then drops specks.
  const int iterations = std::max(1, int(std::ceil(spacing_px_)));
  const cv::Point anchor(-1, -1);
  const OpenCvScope cv_scope;
  cv::dilate(roi_, tmp_, cv::Mat(), anchor, iterations);
  cv::erode(tmp_, roi_, cv::Mat(), anchor, iterations);
  cv::erode(roi_, tmp_, cv::Mat(), anchor, iterations);
  cv::dilate(tmp_, roi_, cv::Mat(), anchor, iterations);
}

DepthFusion::Outcome DepthFusion::locate(double u, double v, Neighbourhood& nb, DepthSample& out) const {
  if (roi_.empty()) return Outcome::NoScan;
  if (!camera_.inside(geometry::Pixel{u, v})) return Outcome::Outside;
  if (!roi_.at<uint8_t>(int(std::floor(v + 0.5)), int(std::floor(u + 0.5)))) return Outcome::NotCovered;
  nb.gather(grid_, u, v, cfg_.radius_px);
  nb.split(cfg_.edge_gap_m, cfg_.min_points);
  return solve(nb, u, v, out);
}

bool DepthFusion::range_span(double u, double v, double half_px, double& nearest, double& farthest) const {
  if (grid_.size() == 0) return false;
  const int c0 = grid_.cell_col(u - half_px), c1 = grid_.cell_col(u + half_px);
  const int r0 = grid_.cell_row(v - half_px), r1 = grid_.cell_row(v + half_px);
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (int cy = r0; cy <= r1; ++cy)
    for (int cx = c0; cx <= c1; ++cx)
      for (const ScanPoint* p = grid_.cell_begin(cx, cy); p != grid_.cell_end(cx, cy); ++p)
        if (std::abs(p->u - u) <= half_px && std::abs(p->v - v) <= half_px) {
          lo = std::min(lo, p->range);
          hi = std::max(hi, p->range);
        }
  if (!(lo <= hi)) return false;
  nearest = lo;
  farthest = hi;
  return true;
}

bool DepthFusion::try_sample(double u, double v, DepthSample& out) const {
  Neighbourhood nb;
  return locate(u, v, nb, out) == Outcome::Ok;
}

Result<DepthSample, FusionError> DepthFusion::sample(double u, double v) const {
  Neighbourhood nb;
  DepthSample out;
  switch (locate(u, v, nb, out)) {
    case Outcome::Ok: return out;
    case Outcome::NoScan:
      return fail(FusionError::NoCoverage, strprintf("pixel (%.2f, %.2f): no scan covers the image", u, v));
    case Outcome::Outside:
      return fail(FusionError::NoCoverage, strprintf("pixel (%.2f, %.2f) is outside the image", u, v));
    case Outcome::NotCovered:
      return fail(FusionError::NoCoverage, strprintf("pixel (%.2f, %.2f) is not covered by the scan", u, v));
    case Outcome::NoSurface:
      return fail(FusionError::TooFewPoints,
                  strprintf("pixel (%.2f, %.2f): no surface of %d or more of the %d scan points within %.1f px",
                            u, v, cfg_.min_points, nb.size(), cfg_.radius_px));
    case Outcome::NotEnclosed:
      return fail(FusionError::EdgeAmbiguous,
                  strprintf("pixel (%.2f, %.2f) lies on a depth edge: none of %d surfaces encloses it", u, v,
                            nb.surfaces()));
    case Outcome::NoPlane:
      return fail(FusionError::TooFewPoints,
                  strprintf("pixel (%.2f, %.2f): fewer than %d scan points fit a plane", u, v, cfg_.min_points));
    case Outcome::EdgeOn: break;
  }
  return fail(FusionError::EdgeAmbiguous, strprintf("pixel (%.2f, %.2f): the surface is seen edge-on", u, v));
}

DepthFusion::Outcome DepthFusion::solve(const Neighbourhood& nb, double u, double v, DepthSample& out) const {
  if (nb.surfaces() == 0) return Outcome::NoSurface;
  const int s = choose_surface(nb, u, v, enclose_margin());
  if (s < 0) return Outcome::NotEnclosed;
  const Eigen::Vector3d ray = camera_.ray(geometry::Pixel{u, v});
  PlaneFit f;
  const auto& span = nb.surface(s);
  if (!fit_plane(nb.points() + span.begin, span.size(), ray, cfg_.range_sigma_mm * 1e-3, cfg_.min_points, f))
    return Outcome::NoPlane;
  double d = 0, sigma_d = 0;
  if (!f.along(ray, d, sigma_d)) return Outcome::EdgeOn;
  out.d = d;
  out.point = d * ray;
  out.normal = f.normal();
  out.plane_offset = f.offset();
  out.sigma_offset_m = sigma_d * std::abs(out.normal.dot(ray));
  out.residual_rms_m = f.rms;
  out.support = f.support;
  return Outcome::Ok;
}

void DepthFusion::dense(cv::Mat& depth, cv::Mat& roi) const {
  const int w = roi_.cols, h = roi_.rows;
  depth.create(h, w, CV_32F);
  depth.setTo(std::numeric_limits<float>::quiet_NaN());
  roi.create(h, w, CV_8U);
  roi.setTo(0);
  if (roi_.empty()) return;
  const int cp = grid_.cell_px();
  const double prior = cfg_.range_sigma_mm * 1e-3, margin = enclose_margin();
  Neighbourhood nb, own;
  std::array<PlaneFit, Neighbourhood::kMaxSurfaces> fits;
  std::array<int8_t, Neighbourhood::kMaxSurfaces> state;  // 0 not fitted, 1 fitted, -1 failed
  for (int y0 = 0; y0 < h; y0 += cp)
    for (int x0 = 0; x0 < w; x0 += cp) {
      const int x1 = std::min(w, x0 + cp), y1 = std::min(h, y0 + cp);
      bool any = false;
      for (int y = y0; y < y1 && !any; ++y)
        any = std::any_of(roi_.ptr<uint8_t>(y) + x0, roi_.ptr<uint8_t>(y) + x1, [](uint8_t m) { return m != 0; });
      if (!any) continue;
      const double uc = 0.5 * (x0 + x1 - 1), vc = 0.5 * (y0 + y1 - 1);
      nb.gather(grid_, uc, vc, cfg_.radius_px);
      nb.split(cfg_.edge_gap_m, cfg_.min_points);
      if (nb.surfaces() == 0) continue;
      // One enclosing surface at the centre: the whole cell sees it; else choose per pixel.
      const bool single = nb.surfaces() == 1 && nb.surrounds(0, uc, vc, margin);
      const Eigen::Vector3d axis = camera_.ray(geometry::Pixel{uc, vc});
      std::fill(state.begin(), state.end(), int8_t(0));
      for (int y = y0; y < y1; ++y) {
        const uint8_t* in = roi_.ptr<uint8_t>(y);
        float* d = depth.ptr<float>(y);
        uint8_t* out = roi.ptr<uint8_t>(y);
        for (int x = x0; x < x1; ++x) {
          if (!in[x]) continue;
          const int s = single ? 0 : choose_surface(nb, x, y, margin);
          if (s < 0) continue;
          if (state[s] == 0) {
            const auto& span = nb.surface(s);
            state[s] = fit_plane(nb.points() + span.begin, span.size(), axis, prior, cfg_.min_points, fits[s]) ? 1 : -1;
          }
          // The cell's plane, unless this pixel lies far off its support: then its own fit.
          const Eigen::Vector3d ray = camera_.ray(geometry::Pixel{double(x), double(y)});
          const PlaneFit& f = fits[s];
          double t = 0, sigma_t = 0;
          if (state[s] < 0 || !f.along(ray, t, sigma_t) ||
              sigma_t > kMaxLeverGain * f.sigma / std::sqrt(double(f.support))) {
            own.gather(grid_, x, y, cfg_.radius_px);
            own.split(cfg_.edge_gap_m, cfg_.min_points);
            DepthSample smp;
            if (solve(own, x, y, smp) != Outcome::Ok) continue;
            t = smp.d;
          }
          d[x] = float(t);
          out[x] = 255;
        }
      }
    }
}

}  // namespace core::fusion
