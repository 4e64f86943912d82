#pragma once
// SubpixelRefiner: inverse-compositional Gauss-Newton (IC-GN, Pan et al. 2013) with a
// first-order (affine, 6-parameter) subset shape function and the ZNSSD criterion, which
// is invariant to gain and offset between the epochs.
//
// The reference subset of a feature is centred on its keypoint rounded to the nearest
// integer pixel, so it needs no interpolation. prepare_reference() keeps a copy of the
// reference image and caches per feature the subset mean, norm and the inverse Gauss-Newton
// Hessian (from 4-point central differences); set_current() prefilters the current image
// for cubic B-spline interpolation; refine() then iterates until the update moves the subset
// by < 1e-3 px (or kMaxIterations). Affine: near the supports a loaded beam's surface
// rotates by ~2 deg, which biases a translation-only subset.
// The subset's gradients are recomputed per refine() into per-thread scratch (no gradient
// images: 40 MB less at 5 MP); the per-pixel loops run in float over rows padded to a
// multiple of kLanes, written so that the compiler vectorises them (SSE, NEON); the sums
// are kept per lane and added in a fixed order, so results do not depend on the threads.
#include <opencv2/core.hpp>
#include <vector>

#include "core/common/bounded_vector.hpp"
#include "core/matching/bspline_image.hpp"
#include "core/matching/matching.hpp"
#include "core/matching/worker_pool.hpp"

namespace core::matching {

struct Refinement {
  double u = 0, v = 0;        // displacement of the subset centre (cur - ref), px
  float affine[4] = {0, 0, 0, 0};  // du/dx du/dy dv/dx dv/dy
  double zncc = 0;
  // 1-sigma of u, v: residual variance x inverse Hessian, the variance inflated where the
  // residual and the gradients are correlated between neighbouring pixels (lag-1 sandwich)
  double sigma_u = 0, sigma_v = 0;
  int iterations = 0;
};

class SubpixelRefiner {
 public:
  static constexpr int kMaxIterations = 20;
  static constexpr double kConvergencePx = 1e-3;
  static constexpr double kMaxVarianceInflation = 25;  // of sigma_u/v^2 by correlated residuals (5 x in sigma)
  static constexpr int kLanes = BsplineImage::kLanes;  // floats per vector register (SSE, NEON)

  SubpixelRefiner(int subset_radius, int max_width, int max_height, size_t max_features, int threads);

  // grey CV_8U; one subset per keypoint, centred on the rounded keypoint. Keypoints must
  // lie at least border() px inside the image (FeatureDetector drops the others).
  Status<MatchError> prepare_reference(const cv::Mat& grey, const std::vector<cv::KeyPoint>& keypoints,
                                       WorkerPool& pool);
  Status<MatchError> set_current(const cv::Mat& grey, WorkerPool& pool);

  int border() const { return radius_ + 2; }
  cv::Point centre(int id) const { return subsets_[size_t(id)].centre; }
  const cv::Mat& reference() const { return ref_; }  // the prepared reference image

  // Refines reference subset `id` from the initial displacement (u0, v0). False if the
  // subset is textureless, the warp leaves the current image or it does not converge.
  // `thread` selects the scratch buffer (0 .. threads-1); calls with different threads may
  // run concurrently.
  bool refine(int id, double u0, double v0, int thread, Refinement& out);

 private:
  struct Subset {
    cv::Point centre;
    float mean = 0, norm = 0;  // of the reference grey values
    cv::Matx<double, 6, 6> h_inv;
    bool valid = false;
  };
  // One thread's subset arrays, side_ rows of stride_ floats; the pads stay zero in f, gx, gy.
  struct Scratch {
    std::vector<float> f, gx, gy;  // reference grey minus an offset, its gradients
    std::vector<float> g;          // warped current subset
  };
  void load_subset(const Subset& s, float offset, Scratch& w) const;
  void prepare_subset(Subset& s, Scratch& w) const;

  int radius_, side_, stride_;
  cv::Mat ref_, ref_buf_;         // reference grey (CV_8U copy), reserved
  BoundedVector<Subset> subsets_;
  BsplineImage cur_;
  std::vector<float> dx_;         // per subset element: its column offset dx (pads 0)
  std::vector<Scratch> scratch_;  // per thread
};

}  // namespace core::matching
