#include "core/matching/image_matcher.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "core/common/deadline_watch.hpp"
#include "core/common/opencv_scope.hpp"
#include "core/common/strings.hpp"
#include "core/matching/consistency_filter.hpp"
#include "core/matching/feature_detector.hpp"
#include "core/matching/gated_matcher.hpp"
#include "core/matching/global_model.hpp"
#include "core/matching/subpixel_refiner.hpp"
#include "core/matching/worker_pool.hpp"

namespace core::matching {

namespace {
constexpr double kMaxRefinementMovePx = 2.0;  // refined vs initial position
}

struct ImageMatcher::State {
  State(const MatcherConfig& cfg, int w, int h)
      : width(w),
        height(h),
        pool(cfg.threads),
        refiner(cfg.subset_radius, w, h, size_t(cfg.max_features), pool.threads(), cfg.grow_subsets),
        detector(cfg, refiner.border(), w, h, pool.threads()),
        matcher(cfg, w, h),
        consistency(cfg, w, h),
        global(w, h),
        candidates(size_t(cfg.max_features)),
        results(size_t(cfg.max_features)),
        accepted(size_t(cfg.max_features)) {
    ref_kp.reserve(size_t(cfg.max_features));
    cur_kp.reserve(size_t(cfg.max_features));
    for (cv::Mat* m : {&warped_buf, &warped_mask_buf, &valid_buf}) m->create(h, w, CV_8U);
  }
  int width, height;
  WorkerPool pool;
  SubpixelRefiner refiner;
  FeatureDetector detector;
  GatedMatcher matcher;
  ConsistencyFilter consistency;
  GlobalModel global;
  std::vector<cv::KeyPoint> ref_kp, cur_kp;
  // the global stage's warped current image and mask
  cv::Mat warped_buf, warped_mask_buf, valid_buf, warped, warped_mask;
  cv::Matx33d h = cv::Matx33d::eye();  // global stage: reference -> current
  cv::Mat ref_desc, cur_desc;
  cv::Size ref_size;
  bool has_reference = false;
  BoundedVector<Candidate> candidates;
  BoundedVector<Refinement> results;     // one per candidate
  BoundedVector<unsigned char> accepted; // one per candidate
};

ImageMatcher::ImageMatcher(const MatcherConfig& cfg, int max_width, int max_height)
    : cfg_(cfg), s_(new State(cfg, max_width, max_height)) {}

ImageMatcher::~ImageMatcher() { delete s_; }

bool ImageMatcher::has_reference() const { return s_->has_reference; }
int ImageMatcher::reference_features() const { return s_->has_reference ? int(s_->ref_kp.size()) : 0; }
cv::Point ImageMatcher::reference_centre(int id) const { return s_->refiner.centre(id); }
int ImageMatcher::reference_radius(int id) const { return s_->refiner.radius(id); }
int ImageMatcher::shrink_reference_subset(int id, int thread) { return s_->refiner.shrink(id, thread); }
WorkerPool& ImageMatcher::pool() { return s_->pool; }

namespace {
Status<MatchError> check_input(const cv::Mat& grey, const cv::Mat& mask, int max_w, int max_h,
                               const char* what) {
  if (grey.empty() || grey.type() != CV_8U)
    return fail(MatchError::BadInput, strprintf("%s image: need a non-empty 8-bit grey image (type %d)",
                                                what, grey.type()));
  if (grey.cols > max_w || grey.rows > max_h)
    return fail(MatchError::BadInput, strprintf("%s image %dx%d exceeds the capacity %dx%d", what,
                                                grey.cols, grey.rows, max_w, max_h));
  if (!mask.empty() && (mask.type() != CV_8U || mask.size() != grey.size()))
    return fail(MatchError::BadInput, strprintf("%s mask: need 8-bit %dx%d, got %dx%d type %d", what,
                                                grey.cols, grey.rows, mask.cols, mask.rows, mask.type()));
  return {};
}

Status<MatchError> time_limit(const Deadline& d, const char* after) {
  return fail(MatchError::TimeLimit, strprintf("time limit %lld ms reached after %s", d.limit_ms(), after));
}
}  // namespace

Status<MatchError> ImageMatcher::prepare_reference(const cv::Mat& grey, const cv::Mat& mask) {
  State& s = *s_;
  s.has_reference = false;
  if (auto st = check_input(grey, mask, s.width, s.height, "reference"); !st) return st;
  if (auto st = s.detector.detect(grey, mask, s.pool, s.ref_kp, s.ref_desc); !st) return st;
  if (auto st = s.refiner.prepare_reference(grey, s.ref_kp, s.pool); !st) return st;
  s.global.reset(mask);
  s.ref_size = grey.size();
  s.has_reference = true;
  return {};
}

Status<MatchError> ImageMatcher::local_stages(const cv::Mat& grey, const cv::Mat& mask,
                                              std::span<const cv::Point2f> predicted, MatchStats& stats) {
  State& s = *s_;
  if (auto st = s.detector.detect(grey, mask, s.pool, s.cur_kp, s.cur_desc); !st) return st;
  stats.cur_features = int(s.cur_kp.size());
  if (auto st = s.matcher.match(s.ref_kp, s.ref_desc, s.cur_kp, s.cur_desc, predicted, s.pool, s.candidates); !st)
    return st;
  stats.candidates = int(s.candidates.size());
  s.consistency.apply(s.candidates);
  stats.after_consistency = int(s.candidates.size());
  return {};
}

Status<MatchError> ImageMatcher::global_stage(const cv::Mat& grey, const cv::Mat& mask, MatchStats& stats) {
  State& s = *s_;
  auto fit = s.global.estimate(s.refiner.reference(), grey, mask);
  if (!fit) return fit.error();  // NoMatches: nothing was overwritten
  stats.global_matches = fit->matches;
  stats.global_inliers = fit->inliers;
  s.h = fit->h;
  // warped(x) = grey(H x): the current image in the reference's geometry; pixels whose H x
  // leaves the current image (or its mask) are masked out
  const cv::Rect area(cv::Point(), grey.size());
  s.warped = s.warped_buf(area);
  s.warped_mask = s.warped_mask_buf(area);
  try {
    const OpenCvScope cv_scope;
    const int flags = cv::WARP_INVERSE_MAP;
    cv::warpPerspective(grey, s.warped, cv::Mat(s.h), grey.size(), cv::INTER_CUBIC | flags, cv::BORDER_REPLICATE);
    cv::Mat valid = s.valid_buf(area);
    if (mask.empty())
      valid.setTo(255);
    else
      mask.copyTo(valid);
    cv::warpPerspective(valid, s.warped_mask, cv::Mat(s.h), grey.size(), cv::INTER_NEAREST | flags,
                        cv::BORDER_CONSTANT, cv::Scalar(0));
  } catch (const cv::Exception& e) {
    return fail(MatchError::OpenCv, strprintf("global stage: warping the current image: %s", e.what()));
  }
  return local_stages(s.warped, s.warped_mask, {}, stats);
}

namespace {
// A match found in the warped current image, mapped back through the homography: position,
// affine gradients d(cur)/d(ref) = J (I + A) - I, and the sigmas through J (J: the
// homography's Jacobian at the warped position; the u-v correlation is dropped).
void map_back(const cv::Matx33d& h, Match& m) {
  const double x = m.cur_u, y = m.cur_v;
  const double w = h(2, 0) * x + h(2, 1) * y + h(2, 2);
  const double u = (h(0, 0) * x + h(0, 1) * y + h(0, 2)) / w;
  const double v = (h(1, 0) * x + h(1, 1) * y + h(1, 2)) / w;
  const cv::Matx22d j((h(0, 0) - u * h(2, 0)) / w, (h(0, 1) - u * h(2, 1)) / w, (h(1, 0) - v * h(2, 0)) / w,
                      (h(1, 1) - v * h(2, 1)) / w);
  const cv::Matx22d a(1 + m.affine[0], m.affine[1], m.affine[2], 1 + m.affine[3]);
  const cv::Matx22d g = j * a;
  m.affine[0] = float(g(0, 0) - 1);
  m.affine[1] = float(g(0, 1));
  m.affine[2] = float(g(1, 0));
  m.affine[3] = float(g(1, 1) - 1);
  const double su = m.sigma_u, sv = m.sigma_v;
  m.sigma_u = std::hypot(j(0, 0) * su, j(0, 1) * sv);
  m.sigma_v = std::hypot(j(1, 0) * su, j(1, 1) * sv);
  m.cur_u = u;
  m.cur_v = v;
}
}  // namespace

Status<MatchError> ImageMatcher::match(const cv::Mat& grey, const cv::Mat& mask, BoundedVector<Match>& out,
                                       MatchStats& stats, const Deadline& deadline,
                                       std::span<const cv::Point2f> predicted) {
  State& s = *s_;
  out.clear();
  stats = MatchStats{};
  if (!s.has_reference) return fail(MatchError::BadInput, "match() before prepare_reference()");
  if (auto st = check_input(grey, mask, s.width, s.height, "current"); !st) return st;
  if (grey.size() != s.ref_size)
    return fail(MatchError::BadInput, strprintf("current image %dx%d differs from the reference %dx%d",
                                                grey.cols, grey.rows, s.ref_size.width, s.ref_size.height));
  stats.ref_features = int(s.ref_kp.size());
  stats.predicted = !predicted.empty();
  bool global = cfg_.global_stage == GlobalStage::Always;
  if (!global) {
    if (auto st = local_stages(grey, mask, predicted, stats); !st) return st;
    stats.fast_consistent = stats.after_consistency;
    const int features = std::max(1, std::min(stats.ref_features, stats.cur_features));
    global = cfg_.global_stage == GlobalStage::Auto &&
             double(stats.after_consistency) < cfg_.global_below * double(features);
  }
  if (deadline.expired()) return time_limit(deadline, "descriptor matching");
  const cv::Mat* current = &grey;
  if (global) {
    // A failed model estimate (NoMatches) leaves the fast path's candidates as they were: in
    // Auto they are kept. Once the model is found, the stages run on the warped image.
    auto st = global_stage(grey, mask, stats);
    if (st) {
      stats.global_stage = true;
      current = &s.warped;
    } else if (cfg_.global_stage == GlobalStage::Always || st.code() != MatchError::NoMatches ||
               stats.cur_features == 0) {
      return st;
    }
    if (deadline.expired()) return time_limit(deadline, "the global stage");
  }
  if (auto st = s.refiner.set_current(*current, s.pool); !st) return st;
  if (deadline.expired()) return time_limit(deadline, "the interpolation of the current image");

  // Refinement: the initial guess is the matched keypoint moved by the reference's rounding.
  const size_t n = s.candidates.size();
  if (!s.results.try_resize(n) || !s.accepted.try_resize(n))
    return fail(MatchError::CapacityExceeded, strprintf("%zu matches exceed the capacity", n));
  const double zncc_min = cfg_.min_zncc;
  DeadlineWatch watch(deadline);
  core::ProgressMeter* const meter = progress_;
  if (meter) meter->begin(n);
  auto body = [&](int thread, size_t b, size_t e) {
    size_t i = b;
    for (; i < e && !watch.stop(i - b); ++i) {
      if (meter && i > b && (i - b) % DeadlineWatch::kStride == 0) meter->advance(DeadlineWatch::kStride);
      const Candidate& c = s.candidates[i];
      const double u0 = double(c.cur_pt.x) - c.ref_pt.x, v0 = double(c.cur_pt.y) - c.ref_pt.y;
      Refinement& r = s.results[i];
      auto good = [&] { return r.zncc >= zncc_min && std::hypot(r.u - u0, r.v - v0) <= kMaxRefinementMovePx; };
      s.accepted[i] = (s.refiner.refine(c.ref, u0, v0, thread, r) && good()) ||
                      (s.refiner.refine_smallest(c.ref, u0, v0, thread, r) && good());
    }
    watch.finished(i - b);
    if (meter && i > b) meter->advance((i - b - 1) % DeadlineWatch::kStride + 1);
  };
  s.pool.run(n, body);
  if (watch.stopped())
    return fail(MatchError::TimeLimit, strprintf("time limit %lld ms reached in refinement after %zu of %zu features",
                                                 deadline.limit_ms(), watch.done(), n));

  for (size_t i = 0; i < n; ++i) {
    if (!s.accepted[i]) continue;
    const Candidate& c = s.candidates[i];
    const Refinement& r = s.results[i];
    const cv::Point centre = s.refiner.centre(c.ref);
    Match m;
    m.id = c.ref;
    m.ref_u = centre.x;
    m.ref_v = centre.y;
    m.cur_u = centre.x + r.u;
    m.cur_v = centre.y + r.v;
    m.zncc = r.zncc;
    m.sigma_u = r.sigma_u;
    m.sigma_v = r.sigma_v;
    m.descriptor_distance = c.distance;
    for (int k = 0; k < 4; ++k) m.affine[k] = r.affine[k];
    if (stats.global_stage) map_back(s.h, m);
    if (!out.try_push(m))
      return fail(MatchError::CapacityExceeded, strprintf("more than %zu matches", out.capacity()));
  }
  stats.accepted = int(out.size());
  if (out.empty())
    return fail(MatchError::NoMatches,
                strprintf("no match survived: %d reference / %d current features, %d candidates within "
                          "%.1f px, %d locally consistent, 0 refined with zncc >= %.2f",
                          stats.ref_features, stats.cur_features, stats.candidates, cfg_.max_disp_px,
                          stats.after_consistency, cfg_.min_zncc));
  return {};
}

}  // namespace core::matching
