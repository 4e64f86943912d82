#include "core/pipeline/epoch_processor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <variant>
#include <vector>

#include "core/analysis/summary_stats.hpp"
#include "core/common/deadline_watch.hpp"
#include "core/common/strings.hpp"
#include "core/displacement/point_displacement.hpp"
#include "core/displacement/surface_point.hpp"
#include "core/pipeline/lvdt_comparison.hpp"
#include "core/pipeline/warp_check.hpp"

namespace core::pipeline {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr size_t kMaxSensors = 32;

Status<PipelineError> time_limit(const Deadline& d, const char* after) {
  return fail(PipelineError::TimeLimit, strprintf("time limit %lld ms reached after %s", d.limit_ms(), after));
}

Status<PipelineError> time_limit(const Deadline& d, const char* in, const DeadlineWatch& w, size_t n, const char* what) {
  return fail(PipelineError::TimeLimit, strprintf("time limit %lld ms reached in %s after %zu of %zu %s", d.limit_ms(), in,
                                                  w.done(), n, what));
}

// The file behind an input's image or scan, for a message: the meta's path, else the one
// the caller named, else "?".
std::string image_file_of(const EpochInput& in) {
  if (!in.meta->image_file.empty()) return in.meta->image_file.string();
  return in.image_file ? in.image_file : "?";
}
std::string scan_file_of(const EpochInput& in) {
  if (!in.meta->scan_file.empty()) return in.meta->scan_file.string();
  return in.scan_file ? in.scan_file : "?";
}

}  // namespace

struct EpochProcessor::State {
  fusion::DepthFusion fusion;
  // built at set_reference(): the motion gate in pixels depends on the reference's D
  std::optional<matching::ImageMatcher> matcher;
  cv::Mat mask;
  core::BoundedVector<matching::Match> matches;
  // D fits of the reference features (set_reference) and of the current matches (process)
  std::vector<fusion::DepthSample> ref_samples, cur_samples;
  std::vector<unsigned char> ref_valid, cur_valid;
  // the subset straddles a depth edge: per reference feature, per current match
  std::vector<unsigned char> ref_edge, cur_edge;
  // where each reference feature should be in the current image (the camera models)
  std::vector<cv::Point2f> predicted;
  // the matches' warps against their neighbours', and the reference D of each match
  WarpCheck warp;
  std::vector<double> match_d;
  // the reference epoch's geometry and sensors (copied at set_reference)
  geometry::Camera ref_camera;
  std::vector<io::SensorReading> ref_sensors;
  bool has_reference = false;
  double max_disp_px = 0, gsd_mm = 0;
  double median_d = 0;  // m, of the reference: the prediction's distance for features without D
  // scratch for statistics
  std::vector<double> values, scratch;

  explicit State(const ProcessorConfig& c)
      : fusion(c.fusion, c.capacities),
        matches(size_t(c.matcher.max_features)),
        ref_samples(size_t(c.matcher.max_features)),
        cur_samples(size_t(c.matcher.max_features)),
        ref_valid(size_t(c.matcher.max_features), 0),
        cur_valid(size_t(c.matcher.max_features), 0),
        ref_edge(size_t(c.matcher.max_features), 0),
        cur_edge(size_t(c.matcher.max_features), 0),
        predicted(size_t(c.matcher.max_features)),
        warp(c.capacities.max_width, c.capacities.max_height, size_t(c.matcher.max_features)),
        match_d(size_t(c.matcher.max_features)),
        values(size_t(c.matcher.max_features)),
        scratch(size_t(c.matcher.max_features)) {
    mask.create(c.capacities.max_height, c.capacities.max_width, CV_8U);
  }
};

EpochProcessor::EpochProcessor(const ProcessorConfig& cfg) : cfg_(cfg), s_(std::make_unique<State>(cfg)) {}
EpochProcessor::~EpochProcessor() = default;

void EpochProcessor::reserve(EpochResult& r) const {
  r.points.reserve(size_t(cfg_.matcher.max_features));
  r.lvdt.reserve(kMaxSensors);
}

const fusion::DepthFusion& EpochProcessor::fusion() const { return s_->fusion; }

void EpochProcessor::reference_features(core::BoundedVector<ReferenceFeature>& out) const {
  out.clear();
  const State& s = *s_;
  if (!s.has_reference || !s.matcher) return;
  const int n = s.matcher->reference_features();
  for (int i = 0; i < n && out.size() < out.capacity(); ++i) {
    if (!s.ref_valid[size_t(i)]) continue;
    const cv::Point c = s.matcher->reference_centre(i);
    const auto pt = displacement::surface_point(s.ref_camera, s.ref_samples[size_t(i)], c.x, c.y, 0, 0);
    (void)out.try_push({i, double(c.x), double(c.y), s.ref_camera.center() + pt.offset});
  }
}

namespace {

Status<PipelineError> check_input(const EpochInput& in, const fusion::FusionCapacities& cap, const char* which) {
  if (!in.meta || !in.grey || !in.cloud)
    return fail(PipelineError::BadInput, strprintf("%s epoch: incomplete input", which));
  const auto& cam = in.meta->camera;
  if (in.grey->empty() || in.grey->type() != CV_8U)
    return fail(PipelineError::BadInput, strprintf("%s epoch %s: image is not 8-bit grey", which, in.meta->epoch.c_str()));
  if (in.grey->cols != cam.width() || in.grey->rows != cam.height())
    return fail(PipelineError::BadInput,
                strprintf("%s epoch %s: image is %dx%d but epoch.json camera says %dx%d (%s)", which,
                          in.meta->epoch.c_str(), in.grey->cols, in.grey->rows, cam.width(), cam.height(),
                          image_file_of(in).c_str()));
  if (cam.width() > cap.max_width || cam.height() > cap.max_height)
    return fail(PipelineError::BadInput, strprintf("%s epoch %s: image %dx%d exceeds the capacity %dx%d", which,
                                                   in.meta->epoch.c_str(), cam.width(), cam.height(),
                                                   cap.max_width, cap.max_height));
  if (in.roi && !in.roi->empty() && (in.roi->size() != in.grey->size() || in.roi->type() != CV_8U))
    return fail(PipelineError::BadInput, strprintf("%s epoch: ROI mask must be 8-bit and %dx%d", which,
                                                   in.grey->cols, in.grey->rows));
  return {};
}

// The features' mask: the scan's ROI, or with a user mask their intersection, written into
// the reused `buffer` (without one, nothing is copied).
// Whether the square that holds a subset of `radius` px centred at (u, v) straddles a depth
// edge: the scan points under it (the square grown by half the point spacing, so that an
// edge at the subset's border has points on both sides) span more than half the gap that
// separates two surfaces. Half: a mixed return floats between the surfaces.
bool straddles_edge(const fusion::DepthFusion& f, double u, double v, int radius, double edge_gap_m) {
  double lo = 0, hi = 0;
  const double half = radius + 1 + 0.5 * f.point_spacing_px();
  return f.range_span(u, v, half, lo, hi) && hi - lo > 0.5 * edge_gap_m;
}

cv::Mat feature_mask(const cv::Mat& scan_roi, const cv::Mat* user, cv::Mat& buffer) {
  if (!user || user->empty()) return scan_roi;
  cv::Mat m = buffer(cv::Rect(0, 0, scan_roi.cols, scan_roi.rows));
  cv::bitwise_and(scan_roi, *user, m);
  return m;
}

}  // namespace

double EpochProcessor::progress() const {
  switch (Stage(stage_.load(std::memory_order_relaxed))) {
    case Stage::Idle: return NAN;
    case Stage::RefFusion: return 0.0;
    case Stage::RefFeatures: return 0.4;
    case Stage::RefFits: return 0.9;
    case Stage::Fusion: return 0.0;
    case Stage::Matching: {  // the refinement once the matcher began it
      const double f = refined_.fraction();
      return std::isnan(f) ? 0.2 : 0.4 + 0.5 * f;
    }
    case Stage::Fits: return 0.9;
  }
  return NAN;
}

Status<PipelineError> EpochProcessor::set_reference(const EpochInput& ref, const Deadline& deadline) {
  const Running running{this};
  enter(Stage::RefFusion);
  if (auto st = check_input(ref, cfg_.capacities, "reference"); !st) return st;
  State& s = *s_;
  s.has_reference = false;
  if (auto st = s.fusion.build(ref.meta->camera, *ref.cloud); !st)
    return fail(PipelineError::Fusion, strprintf("reference epoch %s (%s): %s", ref.meta->epoch.c_str(),
                                                 scan_file_of(ref).c_str(), st.message().c_str()));
  if (deadline.expired()) return time_limit(deadline, "fusion");
  // ground sampling distance: the median D over a grid of the image times the pixel angle
  const auto& cam = ref.meta->camera;
  int n = 0;
  double ds[49];
  for (int i = 1; i <= 7; ++i)
    for (int j = 1; j <= 7; ++j)
      if (auto smp = s.fusion.sample(cam.width() * i / 8.0, cam.height() * j / 8.0)) ds[n++] = smp->d;
  const double cu = (cam.width() - 1) / 2.0, cv_ = (cam.height() - 1) / 2.0;
  const double pixel_angle = std::acos(std::clamp(cam.ray({cu, cv_}).dot(cam.ray({cu + 1, cv_})), -1.0, 1.0));
  if (n > 0) {
    std::nth_element(ds, ds + n / 2, ds + n);
    s.median_d = ds[n / 2];
    s.gsd_mm = s.median_d * pixel_angle * 1e3;
  } else {
    s.gsd_mm = 0;
    s.median_d = 0;
  }
  s.max_disp_px = cfg_.matcher.max_disp_px;
  if (cfg_.max_disp_mm > 0) {
    if (!(s.gsd_mm > 0))
      return fail(PipelineError::Fusion, strprintf("reference epoch %s: no D to convert --max-disp-mm to pixels",
                                                   ref.meta->epoch.c_str()));
    s.max_disp_px = cfg_.max_disp_mm / s.gsd_mm;
  }
  if (!s.matcher || s.matcher->config().max_disp_px != s.max_disp_px) {
    matching::MatcherConfig mc = cfg_.matcher;
    mc.max_disp_px = s.max_disp_px;
    s.matcher.emplace(mc, cfg_.capacities.max_width, cfg_.capacities.max_height);
  }

  enter(Stage::RefFeatures);
  if (auto st = s.matcher->prepare_reference(*ref.grey, feature_mask(s.fusion.roi(), ref.roi, s.mask)); !st)
    return fail(PipelineError::Matching, strprintf("reference epoch %s (%s): %s", ref.meta->epoch.c_str(),
                                                   image_file_of(ref).c_str(), st.message().c_str()));
  if (deadline.expired()) return time_limit(deadline, "the reference features");
  // D of every reference feature, before the fusion's buffers go to the current epochs
  const auto nref = size_t(s.matcher->reference_features());
  enter(Stage::RefFits);
  DeadlineWatch watch(deadline);
  auto fit = [&](int thread, size_t b, size_t e) {
    size_t i = b;
    for (; i < e && !watch.stop(i - b); ++i) {
      const cv::Point c = s.matcher->reference_centre(int(i));
      auto smp = s.fusion.sample(c.x, c.y);
      s.ref_valid[i] = smp.ok();
      if (smp) s.ref_samples[i] = *smp;
      // A subset grown where the texture is weak shrinks back while it, with half its radius
      // to spare (the current epoch's check must pass too), reaches over a depth edge.
      const int base = cfg_.matcher.subset_radius;
      int radius = s.matcher->reference_radius(int(i));
      auto straddles = [&](int r) {
        return straddles_edge(s.fusion, c.x, c.y, r > base ? r + r / 2 : r, cfg_.fusion.edge_gap_m);
      };
      bool edge = smp && straddles(radius);
      while (edge && radius > base) edge = straddles(radius = s.matcher->shrink_reference_subset(int(i), thread));
      s.ref_edge[i] = edge;
    }
    watch.finished(i - b);
  };
  s.matcher->pool().run(nref, fit);
  if (watch.stopped()) return time_limit(deadline, "the D fits", watch, nref, "reference features");
  s.ref_camera = ref.meta->camera;
  s.ref_sensors = ref.meta->sensors;
  s.has_reference = true;
  return {};
}

namespace {

bool same_camera(const geometry::Camera& a, const geometry::Camera& b) {
  if (a.model().index() != b.model().index()) return false;
  if (const auto* pa = std::get_if<geometry::PinholeCamera>(&a.model())) {
    const auto &p = pa->params(), &q = std::get<geometry::PinholeCamera>(b.model()).params();
    return p.width == q.width && p.height == q.height && p.fx == q.fx && p.fy == q.fy && p.cx == q.cx &&
           p.cy == q.cy && p.distortion == q.distortion && p.rotation == q.rotation && p.center == q.center;
  }
  const auto &p = std::get<geometry::PixelAngleCamera>(a.model()).params();
  const auto &q = std::get<geometry::PixelAngleCamera>(b.model()).params();
  return p.width == q.width && p.height == q.height && p.cx == q.cx && p.cy == q.cy &&
         p.pixel_angle == q.pixel_angle && p.principal_hz == q.principal_hz && p.principal_v == q.principal_v &&
         p.center == q.center;
}

analysis::SummaryStats column_stats(const core::BoundedVector<displacement::PointDisplacement>& pts,
                                    std::vector<double>& values, std::vector<double>& scratch,
                                    double (*get)(const displacement::PointDisplacement&)) {
  for (size_t i = 0; i < pts.size(); ++i) values[i] = get(pts[i]);
  return analysis::summarize(std::span<const double>(values.data(), pts.size()), scratch);
}

}  // namespace

Status<PipelineError> EpochProcessor::process(const EpochInput& cur, EpochResult& out, const Deadline& deadline) {
  const Running running{this};
  enter(Stage::Fusion);
  State& s = *s_;
  if (!s.has_reference) return fail(PipelineError::NoReference, "no reference epoch set");
  if (auto st = check_input(cur, cfg_.capacities, "current"); !st) return st;
  const auto t_start = Clock::now();
  out.points.clear();
  out.lvdt.clear();
  out.depth_rejected = 0;
  out.integrity_rejected = 0;
  out.flagged = 0;
  out.significant = 0;
  out.max_disp_px = s.max_disp_px;
  out.gsd_mm = s.gsd_mm;
  const char* eid = cur.meta->epoch.c_str();

  if (auto st = s.fusion.build(cur.meta->camera, *cur.cloud); !st)
    return fail(PipelineError::Fusion, strprintf("current epoch %s (%s): %s", eid, scan_file_of(cur).c_str(),
                                                 st.message().c_str()));
  out.times.fusion_s = seconds_since(t_start);
  if (deadline.expired()) return time_limit(deadline, "fusion");

  const auto t_match = Clock::now();
  enter(Stage::Matching);
  const auto& cam = cur.meta->camera;
  // The prediction: each reference feature's 3D point (its D, else the median D along its
  // ray) projected into the current camera, so that the motion gate bounds the structure's
  // motion, not a change of the instrument's pointing. Not needed for the same camera.
  std::span<const cv::Point2f> predicted;
  if (!same_camera(s.ref_camera, cam)) {
    const size_t nref = size_t(s.matcher->reference_features());
    const geometry::Vec3 shift = s.ref_camera.center() - cam.center();
    for (size_t i = 0; i < nref; ++i) {
      const cv::Point c = s.matcher->reference_centre(int(i));
      const geometry::Vec3 offset =
          s.ref_valid[i] ? s.ref_samples[i].point : geometry::Vec3(s.ref_camera.ray({double(c.x), double(c.y)}) * s.median_d);
      geometry::Pixel px;
      const bool seen = s.median_d > 0 || s.ref_valid[i];
      // behind the current camera: a point far outside the image, whose gate holds nothing
      s.predicted[i] = !seen ? cv::Point2f(NAN, NAN)
                       : cam.project_offset(offset + shift, px) && std::abs(px.u) < 1e5 && std::abs(px.v) < 1e5
                           ? cv::Point2f(float(px.u), float(px.v))
                                                                : cv::Point2f(-1e5f, -1e5f);
    }
    predicted = std::span<const cv::Point2f>(s.predicted.data(), nref);
  }
  refined_.begin(0);
  s.matcher->set_progress(&refined_);
  if (auto st = s.matcher->match(*cur.grey, feature_mask(s.fusion.roi(), cur.roi, s.mask), s.matches,
                                out.match_stats, deadline, predicted);
      !st) {
    if (st.code() == matching::MatchError::TimeLimit) return fail(PipelineError::TimeLimit, st.message());
    return fail(PipelineError::Matching, strprintf("current epoch %s (%s): %s", eid, image_file_of(cur).c_str(),
                                                   st.message().c_str()));
  }
  out.times.matching_s = seconds_since(t_match);

  const auto t_disp = Clock::now();
  enter(Stage::Fits);
  const geometry::Vec3& c_ref = s.ref_camera.center();
  const geometry::Vec3& c_cur = cam.center();
  // D of the matches in the current epoch, split over the matcher's threads
  DeadlineWatch watch(deadline);
  auto fit = [&](int, size_t b, size_t e) {
    size_t i = b;
    for (; i < e && !watch.stop(i - b); ++i) {
      const matching::Match& m = s.matches[i];
      s.cur_valid[i] = 0;
      if (!s.ref_valid[size_t(m.id)]) continue;
      s.cur_valid[i] = s.fusion.try_sample(m.cur_u, m.cur_v, s.cur_samples[i]);
      s.cur_edge[i] = s.cur_valid[i] &&
                      straddles_edge(s.fusion, m.cur_u, m.cur_v, s.matcher->reference_radius(m.id),
                                     cfg_.fusion.edge_gap_m);
    }
    watch.finished(i - b);
  };
  s.matcher->pool().run(s.matches.size(), fit);
  if (watch.stopped()) return time_limit(deadline, "the D fits", watch, s.matches.size(), "matches");
  const std::span<const matching::Match> matches(s.matches.data(), s.matches.size());
  if (cfg_.integrity) {
    for (size_t i = 0; i < matches.size(); ++i) {
      const size_t id = size_t(matches[i].id);
      s.match_d[i] = s.ref_valid[id] ? s.ref_samples[id].d : NAN;
    }
    s.warp.run(matches, std::span<const double>(s.match_d.data(), matches.size()), cfg_.fusion.edge_gap_m);
  }
  const double lever_px = cfg_.matcher.subset_radius / std::sqrt(3.0);
  for (size_t i = 0; i < s.matches.size(); ++i) {
    const matching::Match& m = s.matches[i];
    const size_t id = size_t(m.id);
    if (!s.cur_valid[i]) {
      ++out.depth_rejected;
      continue;
    }
    const fusion::DepthSample& cur_smp = s.cur_samples[i];
    // A D change beyond the gap that separates two surfaces is not motion: the feature's
    // neighbourhood was fitted on different surfaces in the two epochs (at a depth edge the
    // moving element covers or uncovers the background). Its 3D points would be meters
    // apart along the rays.
    if (std::abs(cur_smp.d - s.ref_samples[id].d) > cfg_.fusion.edge_gap_m) {
      ++out.depth_rejected;
      continue;
    }
    // A subset over a depth edge mixes two surfaces that move differently: its position
    // follows either, or neither, and no sigma of the fit says which.
    if (cfg_.integrity && (s.ref_edge[id] || s.cur_edge[i])) {
      ++out.integrity_rejected;
      continue;
    }
    // A warp no neighbour shares: the position moved with it, by up to the warp error times
    // the lever arm of the subset's texture; reported with that in its sigma, and flagged.
    double sigma_u = m.sigma_u, sigma_v = m.sigma_v;
    auto flag = displacement::PointFlag::None;
    const double warp_px = s.warp.deviation(i) * lever_px;  // NaN: not judged
    if (cfg_.integrity && s.warp.deviation(i) > cfg_.warp_flag &&
        warp_px > cfg_.warp_over_sigma * std::hypot(m.sigma_u, m.sigma_v)) {
      const double e = warp_px;
      sigma_u = std::hypot(sigma_u, e);
      sigma_v = std::hypot(sigma_v, e);
      flag = displacement::PointFlag::Warp;
    }
    const auto ref_pt = displacement::surface_point(s.ref_camera, s.ref_samples[id], m.ref_u, m.ref_v, 0, 0);
    const auto cur_pt = displacement::surface_point(cam, cur_smp, m.cur_u, m.cur_v, sigma_u, sigma_v);
    auto p = displacement::make_displacement(c_ref, ref_pt, c_cur, cur_pt, cfg_.alpha);
    p.id = m.id;
    p.ref_u = m.ref_u;
    p.ref_v = m.ref_v;
    p.cur_u = m.cur_u;
    p.cur_v = m.cur_v;
    p.zncc = m.zncc;
    p.sigma_u = sigma_u;
    p.sigma_v = sigma_v;
    for (int k = 0; k < 4; ++k) p.affine[k] = m.affine[k];
    p.flag = flag;
    out.flagged += flag != displacement::PointFlag::None;
    p.ref_support = s.ref_samples[id].support;
    p.cur_support = cur_smp.support;
    out.significant += p.test.significant;
    if (!out.points.try_push(p)) break;  // capacity = max_features >= matches: cannot happen
  }
  if (out.points.empty())
    return fail(PipelineError::NoDisplacements,
                strprintf("current epoch %s: %d matches, none with a valid D in both epochs", eid,
                          out.match_stats.accepted));

  out.dx = column_stats(out.points, s.values, s.scratch, [](const displacement::PointDisplacement& p) { return p.d_mm.x(); });
  out.dy = column_stats(out.points, s.values, s.scratch, [](const displacement::PointDisplacement& p) { return p.d_mm.y(); });
  out.dh = column_stats(out.points, s.values, s.scratch, [](const displacement::PointDisplacement& p) { return p.d_mm.z(); });
  out.d3d = column_stats(out.points, s.values, s.scratch, [](const displacement::PointDisplacement& p) { return p.d3d_mm; });
  out.dh_vs_zero = analysis::one_sample_t_test(out.dh, 0.0, cfg_.alpha);

  // contact sensors: compare each sensor's change with the features around it
  const std::span<const displacement::PointDisplacement> pts(out.points.data(), out.points.size());
  for (const io::SensorReading& sc : cur.meta->sensors)
    for (const io::SensorReading& sr : s.ref_sensors) {
      LvdtComparison c;
      if (sr.id == sc.id && compare_sensor(sr, sc, pts, cfg_.lvdt_radius_m, c) && !out.lvdt.try_push(c)) break;
    }
  out.times.displacement_s = seconds_since(t_disp);
  out.times.total_s = seconds_since(t_start);
  return {};
}

}  // namespace core::pipeline
