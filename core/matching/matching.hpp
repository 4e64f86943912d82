#pragma once
// Feature matching between the reference epoch and the current one, with sub-pixel
// refinement. Public types shared by the matcher's parts; see image_matcher.hpp.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/common/bounded_vector.hpp"
#include "core/common/result.hpp"

namespace core::matching {

enum class MatchError {
  BadInput,          // empty image, wrong type, size beyond capacity
  Unsupported,       // detector unknown or not available (SURF is non-free)
  CapacityExceeded,
  NoFeatures,        // detector found nothing
  NoMatches,         // nothing survived matching / rejection
  OpenCv,            // an OpenCV exception, message carries its text
  TimeLimit,         // the caller's deadline passed (core/common/deadline.hpp)
};

enum class Detector { Orb, Akaze, Brisk, Sift, Kaze };
// "orb" "akaze" "brisk" "sift" "kaze"; "surf" -> Unsupported with a message saying it is non-free.
Result<Detector, MatchError> parse_detector(const std::string& name);
const char* to_string(Detector d);

// The global stage (core/matching/global_model.hpp): Auto runs it when the fast path's
// consistent matches are fewer than global_below of the features; Off never, Always every time.
enum class GlobalStage { Auto, Off, Always };
// "auto" "off" "always"
Result<GlobalStage, MatchError> parse_global_stage(const std::string& name);
const char* to_string(GlobalStage g);

struct MatcherConfig {
  Detector detector = Detector::Orb;
  int max_features = 20000;     // per image
  int grid_cols = 16;           // detection buckets: features spread over the image
  int grid_rows = 12;
  double max_disp_px = 40;      // motion gate: candidates only within this radius
  double ratio = 0.8;           // Lowe ratio test (second best / best)
  bool cross_check = true;
  int consistency_k = 8;        // neighbours for the local-consistency filter
  double consistency_px = 2.0;  // max deviation of a match's motion from its neighbours' median
  int subset_radius = 10;       // IC-GN subset half size: (2r+1)^2 pixels
  // Grow the subset (to 3r/2, 2r, 3r) where the texture is weak (subpixel_refiner.hpp):
  // about 2x the refinement's instructions on the bench pair (its background wall grows too)
  bool grow_subsets = false;
  double min_zncc = 0.8;        // refined matches below are rejected
  GlobalStage global_stage = GlobalStage::Auto;
  double global_below = 0.2;    // Auto: consistent matches / min(reference, current features)
  int threads = 1;
};

// One accepted match. ref_* is the feature position in the reference image (integer pixel
// where the sub-pixel subset is centred), cur_* the refined sub-pixel position in the current
// image, in OpenCV pixel conventions (centre of the top-left pixel = (0, 0)).
struct Match {
  int id = 0;            // index of the reference feature: stable for a reference epoch
  double ref_u = 0, ref_v = 0;
  double cur_u = 0, cur_v = 0;
  double zncc = 0;       // of the refined subset
  double sigma_u = 0, sigma_v = 0;  // 1-sigma of cur_u / cur_v (px) from the Gauss-Newton fit
  float descriptor_distance = 0;
  float affine[4] = {0, 0, 0, 0};   // du/dx du/dy dv/dx dv/dy of the subset warp
};

struct MatchStats {
  int ref_features = 0;
  int cur_features = 0;
  int candidates = 0;         // descriptor matches before outlier rejection
  int after_consistency = 0;
  int accepted = 0;           // after sub-pixel refinement
  int fast_consistent = 0;    // after_consistency of the fast path (before a global stage)
  bool predicted = false;     // the gates were centred on a prediction (camera models)
  bool global_stage = false;  // the matches come from the global stage
  int global_matches = 0;     // its cross-checked multi-scale matches
  int global_inliers = 0;     // of its homography
};

}  // namespace core::matching
