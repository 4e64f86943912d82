#pragma once
// ImageMatcher: prepare_reference() once per reference epoch (features, descriptors and the
// reference subsets' gradients are cached), then match() for every later epoch.
//
//   detect (grid buckets over the mask) -> gated descriptor matching (only candidates within
//   max_disp_px; ratio test and cross check) -> local consistency with neighbouring matches
//   (keeps a genuinely bending structure, unlike a global homography) -> sub-pixel
//   refinement of every match by inverse-compositional Gauss-Newton with an affine subset
//   and the ZNSSD criterion (robust to illumination gain/offset).
//
// A prediction (where each reference feature should be in the current image, from the camera
// models: core/pipeline) centres the gates, so max_disp_px bounds the structure's motion
// only. When the fast path's consistent matches are few (MatcherConfig::global_stage), the
// global stage (global_model.hpp) fits a homography from multi-scale features, warps the
// current image into the reference's geometry and runs the same local stages there; the
// matches are mapped back into the current image (positions, sigmas, affine gradients).
#include <span>

#include "core/common/deadline.hpp"
#include "core/common/progress_meter.hpp"
#include "core/matching/matching.hpp"
#include "core/matching/worker_pool.hpp"

namespace core::matching {

class ImageMatcher {
 public:
  ImageMatcher(const MatcherConfig& cfg, int max_width, int max_height);
  ~ImageMatcher();

  // grey: CV_8U. mask: empty or CV_8U (255 = use). Keeps the result for later match() calls.
  Status<MatchError> prepare_reference(const cv::Mat& grey, const cv::Mat& mask);
  bool has_reference() const;

  // Matches the current image against the prepared reference; `out` is reserved to
  // cfg.max_features and cleared first. Past the deadline (checked between the stages and
  // every 64 refinements) it stops with MatchError::TimeLimit naming the stage.
  // predicted: empty, or one current-image position per reference feature (non-finite:
  // unknown, gated around the reference position).
  Status<MatchError> match(const cv::Mat& grey, const cv::Mat& mask, BoundedVector<Match>& out,
                           MatchStats& stats, const Deadline& deadline = {},
                           std::span<const cv::Point2f> predicted = {});

  // Where match() reports its refinement: begin(candidates), then the features refined
  // (every 64, from the worker threads: no observer on it); nullptr = nowhere.
  void set_progress(core::ProgressMeter* meter) { progress_ = meter; }

  const MatcherConfig& config() const { return cfg_; }
  // The prepared reference features: their count and integer subset centres (the positions
  // reported as Match::ref_u / ref_v for Match::id).
  int reference_features() const;
  cv::Point reference_centre(int id) const;
  // The radius of feature id's correlation subset (subset_radius or larger where the texture
  // is weak: subpixel_refiner.hpp), for checks of what the subset covers.
  int reference_radius(int id) const;
  // Shrinks it to the next smaller radius (not below subset_radius); returns the new radius.
  // thread: 0 .. pool().threads() - 1, one call per thread at a time.
  int shrink_reference_subset(int id, int thread);
  // The matcher's worker threads, for the caller's own loops between the matcher's calls.
  WorkerPool& pool();

 private:
  MatcherConfig cfg_;
  struct State;
  // detection, gated matching and consistency of `grey` into s_->candidates
  Status<MatchError> local_stages(const cv::Mat& grey, const cv::Mat& mask, std::span<const cv::Point2f> predicted,
                                  MatchStats& stats);
  // the global stage: warps the current image into s_->warped; false if it found no model
  Status<MatchError> global_stage(const cv::Mat& grey, const cv::Mat& mask, MatchStats& stats);
  State* s_ = nullptr;  // all buffers, reserved in the constructor
  core::ProgressMeter* progress_ = nullptr;
};

}  // namespace core::matching
