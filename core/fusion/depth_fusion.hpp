#pragma once
// Fusion of a laser scan into an image: the D channel (3D distance from the camera centre).
//
// build(): projects every scan point once (O(N)) into a grid of cells over the image
// (counting sort into CSR buckets, buffers reserved at construction), keeps per pixel only
// the nearest point (occlusion, one cell at a time), and marks the ROI covered by the scan.
// sample(): D at a sub-pixel location from a robust local plane fit (plane_fit.hpp) to the
// neighbouring scan points (neighbourhood.hpp) of the front-most surface that encloses the
// location: points across a depth edge and mixed returns between two surfaces are rejected,
// never averaged in. A location that no surface encloses (on a depth edge, in a scan shadow)
// is EdgeAmbiguous; outside roi() it is NoCoverage.
// dense(): the same per cell (one neighbourhood and its planes per cell, the surface chosen
// per pixel; pixels far off the cell's support get their own fit), so edges stay sharp.
// Thread safety: after build(), sample() and dense() are const and share nothing mutable
// (their scratch lives on the stack); neither allocates except for error messages.
#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>

#include "core/common/bounded_vector.hpp"
#include "core/common/result.hpp"
#include "core/fusion/scan_grid.hpp"
#include "core/geometry/camera.hpp"
#include "core/io/point_cloud.hpp"

namespace core::fusion {

class Neighbourhood;

enum class FusionError {
  CapacityExceeded,  // image or scan larger than reserved
  NoCoverage,        // the scan does not cover the image (or the queried location)
  TooFewPoints,      // not enough points of one surface near the location
  EdgeAmbiguous,     // the location sits on a depth edge
};

struct FusionConfig {
  int cell_px = 8;              // bucket size of the projection grid
  double radius_px = 16;        // neighbourhood radius for the local fit
  int min_points = 8;           // minimum support of the fitted plane
  double edge_gap_m = 0.02;     // range gap that separates two surfaces
  double range_sigma_mm = 1.5;  // prior range noise (1 sigma) when the bundle gives none
};

struct FusionCapacities {
  int max_width = 2592;
  int max_height = 1944;
  size_t max_points = 400000;
};

// The local surface at a sampled pixel: a plane in world coordinates (as offsets from the
// camera centre), the D value along the pixel's ray, and its uncertainty.
struct DepthSample {
  double d = 0;                                       // metres, camera centre to surface
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // surface point on the ray, offset from camera centre (m)
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();   // unit plane normal, facing the camera
  double plane_offset = 0;                            // normal . X = plane_offset (X offset from centre)
  double sigma_offset_m = 0;                          // 1-sigma of plane_offset from the fit
  double residual_rms_m = 0;                          // rms of the inlier residuals
  int support = 0;                                    // inliers used
};

class DepthFusion {
 public:
  DepthFusion(const FusionConfig& cfg, const FusionCapacities& cap);

  // Projects the cloud through the camera. Reuses the reserved buffers.
  Status<FusionError> build(const geometry::Camera& camera, const io::PointCloud& cloud);

  // D and the local plane at sub-pixel (u, v).
  Result<DepthSample, FusionError> sample(double u, double v) const;
  // The same without the message of a failure (false where sample() fails): the per-epoch
  // path, where a rejected location must cost no heap allocation.
  bool try_sample(double u, double v, DepthSample& out) const;

  // The nearest and farthest scan point (range from the camera centre, metres) among the
  // kept points within the square |u' - u|, |v' - v| <= half_px; false when there are none.
  // A span beyond the edge gap says the square holds a depth edge (or a mixed return).
  bool range_span(double u, double v, double half_px, double& nearest, double& farthest) const;

  // Dense D raster (CV_32F, image size, NaN outside the ROI) and ROI (CV_8U, 255 inside).
  // The returned ROI is roi() less the pixels where no surface could be chosen (depth edges).
  void dense(cv::Mat& depth, cv::Mat& roi) const;
  // Pixels covered by the scan (CV_8U, 255 inside): the closing of the projected points'
  // pixels with a square of about twice the point spacing, less specks narrower than that.
  const cv::Mat& roi() const { return roi_; }
  // Points kept by the last build(): inside the image, in front, nearest in their pixel.
  size_t projected_points() const;
  // Mean spacing of the kept points in the image (pixels), from the last build().
  double point_spacing_px() const { return spacing_px_; }

 private:
  enum class Outcome { Ok, NoScan, Outside, NotCovered, NoSurface, NotEnclosed, NoPlane, EdgeOn };
  // sample() without building messages: the checks, then nb gathered and split, then solve().
  Outcome locate(double u, double v, Neighbourhood& nb, DepthSample& out) const;
  // sample() on a gathered and split neighbourhood, without building messages.
  Outcome solve(const Neighbourhood& nb, double u, double v, DepthSample& out) const;
  void mark_roi(size_t kept);
  // How far outside a surface's points a location may lie and still see it (pixels).
  double enclose_margin() const { return 0.5 * spacing_px_; }

  FusionConfig cfg_;
  FusionCapacities cap_;
  cv::Mat roi_;
  geometry::Camera camera_;
  ScanGrid grid_;
  cv::Mat roi_buf_, tmp_buf_, tmp_;     // backing stores of the largest image, headers of the current
  double spacing_px_ = 0;
};

}  // namespace core::fusion
