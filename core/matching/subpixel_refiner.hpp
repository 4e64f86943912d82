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
// Subset size per feature (SSSIG criterion, Pan et al. 2008): where the reference texture is
// weak (natural wood), the noise floor of a (2r+1)^2 subset is what limits the position. At
// prepare_reference() each subset's noise-only sigma, sqrt(2 kAssumedNoiseDn^2 H^-1) in u and
// v, is predicted from its Hessian; above kGrowAbovePx the subset grows to the next radius
// of r, 3r/2, 2r (the largest whose subset lies inside the image), so the refinement costs
// more only where the texture needs it (MatcherConfig::grow_subsets; off by default). radius(id)
// says the radius a feature uses.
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
  static constexpr int kLevels = 4;              // subset radii r, 3r/2, 2r, 3r
  static constexpr double kAssumedNoiseDn = 2.5;  // grey noise per image (sensor + JPEG) for the prediction
  static constexpr double kGrowAbovePx = 0.01;    // predicted noise-only sigma of u or v that grows the subset

  // grow: subsets grow where the texture is weak (above); false: every subset has subset_radius
  SubpixelRefiner(int subset_radius, int max_width, int max_height, size_t max_features, int threads,
                  bool grow = false);

  // grey CV_8U; one subset per keypoint, centred on the rounded keypoint. Keypoints must
  // lie at least border() px inside the image (FeatureDetector drops the others).
  Status<MatchError> prepare_reference(const cv::Mat& grey, const std::vector<cv::KeyPoint>& keypoints,
                                       WorkerPool& pool);
  Status<MatchError> set_current(const cv::Mat& grey, WorkerPool& pool);

  int border() const { return radius_ + 2; }  // of the smallest subset; larger ones must fit too
  cv::Point centre(int id) const { return subsets_[size_t(id)].centre; }
  int radius(int id) const { return radii_[subsets_[size_t(id)].level]; }
  // Shrinks feature id's subset to the next smaller radius (the caller found that the grown
  // one reaches over a depth edge); returns the new radius. `thread` as for refine().
  int shrink(int id, int thread);
  const cv::Mat& reference() const { return ref_; }  // the prepared reference image

  // Refines reference subset `id` from the initial displacement (u0, v0). False if the
  // subset is textureless, the warp leaves the current image or it does not converge.
  // `thread` selects the scratch buffer (0 .. threads-1); calls with different threads may
  // run concurrently.
  bool refine(int id, double u0, double v0, int thread, Refinement& out);
  // The same with the smallest subset (subset_radius), for a grown subset that failed:
  // a shadow edge or a texture change that the larger subset cannot fit.
  bool refine_smallest(int id, double u0, double v0, int thread, Refinement& out);

 private:
  struct Subset {
    cv::Point centre;
    float mean = 0, norm = 0;  // of the reference grey values
    cv::Matx<double, 6, 6> h_inv;
    int level = 0;  // index into radii_
    bool valid = false;
  };
  // One thread's subset arrays, side rows of stride floats (of the subset's level, at most the
  // largest); the pads stay zero in f, gx, gy.
  struct Scratch {
    std::vector<float> f, gx, gy;  // reference grey minus an offset, its gradients
    std::vector<float> g;          // warped current subset
  };
  void load_subset(const Subset& s, float offset, Scratch& w) const;
  // the subset's mean, norm and inverse Hessian at its level; false if not invertible
  bool prepare_level(Subset& s, Scratch& w) const;
  void prepare_subset(Subset& s, Scratch& w) const;
  bool refine_subset(const Subset& s, double u0, double v0, Scratch& w, Refinement& out) const;
  int side(int level) const { return 2 * radii_[level] + 1; }
  int stride(int level) const { return (side(level) + kLanes - 1) / kLanes * kLanes; }

  int radius_;
  int radii_[kLevels];
  int levels_;  // 1 without growth
  cv::Mat ref_, ref_buf_;         // reference grey (CV_8U copy), reserved
  BoundedVector<Subset> subsets_;
  BsplineImage cur_;
  std::vector<float> dx_[kLevels];  // per level and subset element: its column offset dx (pads 0)
  std::vector<Scratch> scratch_;  // per thread
};

}  // namespace core::matching
