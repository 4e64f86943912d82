#pragma once
// EpochProcessor: the RGB+D method end to end, for one reference and many current epochs.
//
//   set_reference(): fuse the reference scan (D channel), detect and describe the reference
//   features once (their subsets' Hessians too), fit D at every reference feature, and keep
//   these for every later epoch; the reference scan itself is not kept (one fusion's buffers
//   serve the reference, then each current epoch).
//   process(): fuse the current scan, match against the reference features (motion gate,
//   local consistency, sub-pixel refinement), D of each match in both epochs from robust
//   local plane fits, 3D points, displacements, covariances, significance, summary
//   statistics, LVDT comparison. Integrity: a match whose subset straddles a depth edge in
//   either epoch (the scan points under it span more than half the edge gap) is rejected
//   (EpochResult::integrity_rejected): its position mixes two surfaces' motions; a match
//   whose subset warp disagrees with its neighbours' is flagged (`warp`) with a sigma that
//   includes the position error such a warp error carries (EpochResult::flagged).
// Both take a core::Deadline: checked after the stages (fusion, detection, descriptor
// matching, interpolation) and every 64 items of the refinement and D-fit loops (the 3D
// points and statistics that follow take milliseconds); once it has passed they stop with
// PipelineError::TimeLimit, "time limit <ms> ms reached after <stage>" or "... in <stage>
// after N of M features". A deadline
// that does not pass changes no result. After a stop the processor takes the next epoch
// (a stopped set_reference() leaves no reference).
//
// How far the running call got, for a watcher on any thread: progress() (relaxed atomics, no
// lock): the stages as parts of the whole (process: fusion 0-20 %, descriptor matching to
// 40 %, refinement 40-90 % by features refined of the candidates, the D fits and the rest
// to 100 %; set_reference: fusion 0-40 %, the reference features to 90 %, the D fits);
// NaN when no call runs.
//
// All buffers are reserved in the constructor from the capacities; processing an epoch
// does not grow the heap (OpenCV's internal temporaries aside, measured by scripts/bench).
#include <atomic>
#include <memory>
#include <opencv2/core.hpp>

#include "core/common/deadline.hpp"
#include "core/common/progress_meter.hpp"
#include "core/fusion/depth_fusion.hpp"
#include "core/io/epoch_bundle.hpp"
#include "core/io/point_cloud.hpp"
#include "core/matching/image_matcher.hpp"
#include "core/pipeline/epoch_result.hpp"

namespace core::pipeline {

enum class PipelineError {
  BadInput,       // image size / type does not fit the camera or the capacities
  NoReference,    // process() before set_reference()
  Fusion,         // the scan does not cover the image, capacity ...
  Matching,       // no features, no matches, OpenCV error
  NoDisplacements,  // matches exist but none has a valid D in both epochs
  TimeLimit,      // the deadline passed; the message names the stage
};

struct ProcessorConfig {
  matching::MatcherConfig matcher;
  fusion::FusionConfig fusion;
  fusion::FusionCapacities capacities;
  double max_disp_mm = 0;      // > 0: motion gate in mm on the object, overrides matcher.max_disp_px
  double alpha = 0.05;         // significance level of the point tests
  double lvdt_radius_m = 0.10; // features within this distance of a sensor are compared with it
  // Integrity of the rows (docs/contract.md, flags): a match whose subset straddles a depth
  // edge in either epoch is not reported; a match whose fitted warp deviates from its
  // neighbours' (WarpCheck) by more than warp_flag (Frobenius norm of the affine terms'
  // difference) is reported with PointFlag::Warp and its pixel sigma widened by that
  // deviation times the subset's RMS lever arm, radius / sqrt(3) px, when that position
  // error exceeds warp_over_sigma times the fit's own pixel sigma (a warp error the size of
  // the fit's noise is already in that sigma).
  // false: the rows as before these checks (to measure what they change).
  bool integrity = true;
  double warp_flag = 0.03;
  double warp_over_sigma = 3;
};

struct EpochInput {
  const io::EpochMeta* meta = nullptr;
  const cv::Mat* grey = nullptr;        // CV_8U, camera size
  const io::PointCloud* cloud = nullptr;
  const cv::Mat* roi = nullptr;         // optional user mask (CV_8U, 255 = use)
  // the files grey and cloud were read from, for error messages, when meta's image_file and
  // scan_file are empty (the appliance keeps them in PathBuffers: core::io::EpochMetaReader)
  const char* image_file = nullptr;
  const char* scan_file = nullptr;
};

// A reference feature with a valid D: its id (Match::id, PointDisplacement::id), pixel in
// the reference image and world position (m; the camera centre plus the surface offset).
struct ReferenceFeature {
  int id = 0;
  double u = 0, v = 0;
  geometry::Vec3 world = geometry::Vec3::Zero();
};

class EpochProcessor {
 public:
  explicit EpochProcessor(const ProcessorConfig& cfg);
  ~EpochProcessor();

  Status<PipelineError> set_reference(const EpochInput& ref, const Deadline& deadline = {});
  Status<PipelineError> process(const EpochInput& cur, EpochResult& out, const Deadline& deadline = {});
  // The reference features with a valid D, ids ascending, at most out's capacity (the
  // office's map: core/wire geometry records). Nothing before set_reference().
  void reference_features(core::BoundedVector<ReferenceFeature>& out) const;
  // Start-up: reserves a result's buffers to the capacities.
  void reserve(EpochResult& r) const;

  // The last fused scan: the current epoch's after process(), the reference's before.
  const fusion::DepthFusion& fusion() const;
  const ProcessorConfig& config() const { return cfg_; }
  // 0..1 of the running set_reference() or process(); NaN when none runs.
  double progress() const;

 private:
  struct State;
  enum class Stage : int { Idle, RefFusion, RefFeatures, RefFits, Fusion, Matching, Fits };
  // The running call's stage (on its thread), to be read on any thread.
  void enter(Stage st) { stage_.store(int(st), std::memory_order_relaxed); }
  struct Running {  // Idle again when the call returns
    EpochProcessor* p;
    ~Running() { p->enter(Stage::Idle); }
  };
  ProcessorConfig cfg_;
  std::unique_ptr<State> s_;
  std::atomic<int> stage_{0};
  core::ProgressMeter refined_;  // the matcher's refinement (ImageMatcher::set_progress)
};

}  // namespace core::pipeline
