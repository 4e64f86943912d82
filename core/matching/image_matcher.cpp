#include "core/matching/image_matcher.hpp"

#include <cmath>

#include "core/common/deadline_watch.hpp"
#include "core/common/strings.hpp"
#include "core/matching/consistency_filter.hpp"
#include "core/matching/feature_detector.hpp"
#include "core/matching/gated_matcher.hpp"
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
        refiner(cfg.subset_radius, w, h, size_t(cfg.max_features), pool.threads()),
        detector(cfg, refiner.border(), w, h, pool.threads()),
        matcher(cfg, w, h),
        consistency(cfg, w, h),
        candidates(size_t(cfg.max_features)),
        results(size_t(cfg.max_features)),
        accepted(size_t(cfg.max_features)) {
    ref_kp.reserve(size_t(cfg.max_features));
    cur_kp.reserve(size_t(cfg.max_features));
  }
  int width, height;
  WorkerPool pool;
  SubpixelRefiner refiner;
  FeatureDetector detector;
  GatedMatcher matcher;
  ConsistencyFilter consistency;
  std::vector<cv::KeyPoint> ref_kp, cur_kp;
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
  s.ref_size = grey.size();
  s.has_reference = true;
  return {};
}

Status<MatchError> ImageMatcher::match(const cv::Mat& grey, const cv::Mat& mask,
                                       BoundedVector<Match>& out, MatchStats& stats, const Deadline& deadline) {
  State& s = *s_;
  out.clear();
  stats = MatchStats{};
  if (!s.has_reference) return fail(MatchError::BadInput, "match() before prepare_reference()");
  if (auto st = check_input(grey, mask, s.width, s.height, "current"); !st) return st;
  if (grey.size() != s.ref_size)
    return fail(MatchError::BadInput, strprintf("current image %dx%d differs from the reference %dx%d",
                                                grey.cols, grey.rows, s.ref_size.width, s.ref_size.height));
  stats.ref_features = int(s.ref_kp.size());
  if (auto st = s.detector.detect(grey, mask, s.pool, s.cur_kp, s.cur_desc); !st) return st;
  stats.cur_features = int(s.cur_kp.size());
  if (deadline.expired()) return time_limit(deadline, "detection");
  if (auto st = s.matcher.match(s.ref_kp, s.ref_desc, s.cur_kp, s.cur_desc, s.pool, s.candidates); !st)
    return st;
  stats.candidates = int(s.candidates.size());
  s.consistency.apply(s.candidates);
  stats.after_consistency = int(s.candidates.size());
  if (deadline.expired()) return time_limit(deadline, "descriptor matching");
  if (auto st = s.refiner.set_current(grey, s.pool); !st) return st;
  if (deadline.expired()) return time_limit(deadline, "the interpolation of the current image");

  // Refinement: the initial guess is the matched keypoint moved by the reference's rounding.
  const size_t n = s.candidates.size();
  if (!s.results.try_resize(n) || !s.accepted.try_resize(n))
    return fail(MatchError::CapacityExceeded, strprintf("%zu matches exceed the capacity", n));
  const double zncc_min = cfg_.min_zncc;
  DeadlineWatch watch(deadline);
  auto body = [&](int thread, size_t b, size_t e) {
    size_t i = b;
    for (; i < e && !watch.stop(i - b); ++i) {
      const Candidate& c = s.candidates[i];
      const double u0 = double(c.cur_pt.x) - c.ref_pt.x, v0 = double(c.cur_pt.y) - c.ref_pt.y;
      Refinement& r = s.results[i];
      s.accepted[i] = s.refiner.refine(c.ref, u0, v0, thread, r) && r.zncc >= zncc_min &&
                      std::hypot(r.u - u0, r.v - v0) <= kMaxRefinementMovePx;
    }
    watch.finished(i - b);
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
