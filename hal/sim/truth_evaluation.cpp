#include "hal/sim/truth_evaluation.hpp"

#include <cmath>
#include <vector>

namespace hal::sim {

namespace {

struct RegionValues {
  std::vector<double> dh;
  RegionScore score;
  void add(double res_dh, double sigma, bool flagged) {
    dh.push_back(res_dh);
    RegionScore& s = score;
    ++s.rows;
    s.flagged += flagged;
    s.max_abs_dh_mm = std::max(s.max_abs_dh_mm, std::abs(res_dh));
    const bool z_over = !(std::abs(res_dh) < kZLimit * sigma);  // sigma 0 or NaN counts as over
    const bool wrong = std::abs(res_dh) > kWrongMm;
    s.z_over_limit += z_over;
    s.wrong_over_1mm += wrong;
    s.confident_wrong += z_over && wrong;
    s.flagged_z_over += z_over && flagged;
  }
  RegionScore finish(std::vector<double>& scratch) {
    score.dh_mm = core::analysis::summarize(dh, scratch);
    return score;
  }
};

}  // namespace

TruthResiduals evaluate_against_truth(const SceneTruth& truth, const core::geometry::Camera& ref_camera,
                                      const core::geometry::Camera& cur_camera,
                                      std::span<const core::displacement::PointDisplacement> points,
                                      int ref_epoch, int cur_epoch, double margin_m) {
  TruthResiduals r;
  r.points = points.size();
  std::vector<double> dx, dy, dh, px, z;
  RegionValues regions[3], all;
  for (const auto& p : points) {
    const PointTruth t = truth.at(ref_camera, {p.ref_u, p.ref_v}, ref_epoch, cur_epoch, margin_m);
    if (!t.hit) {
      ++r.no_truth;
      continue;
    }
    const core::geometry::Vec3 res = p.d_mm - t.displacement * 1e3;
    regions[int(t.region)].add(res.z(), p.sigma_dh_mm, p.flag != core::displacement::PointFlag::None);
    all.add(res.z(), p.sigma_dh_mm, p.flag != core::displacement::PointFlag::None);
    if (t.region != Region::Interior) continue;
    dx.push_back(res.x());
    dy.push_back(res.y());
    dh.push_back(res.z());
    if (p.sigma_dh_mm > 0) z.push_back(res.z() / p.sigma_dh_mm);
    r.max_abs_dh_mm = std::max(r.max_abs_dh_mm, std::abs(res.z()));
    r.max_abs_d_mm = std::max(r.max_abs_d_mm, res.norm());
    core::geometry::Pixel cur_true;
    if (truth.project(cur_camera, t.ref_world + t.displacement, cur_true))
      px.push_back(std::hypot(p.cur_u - cur_true.u, p.cur_v - cur_true.v));
  }
  r.on_beam = dh.size();
  std::vector<double> scratch(points.size() + 1);
  r.dx_mm = core::analysis::summarize(dx, scratch);
  r.dy_mm = core::analysis::summarize(dy, scratch);
  r.dh_mm = core::analysis::summarize(dh, scratch);
  r.px_error = core::analysis::summarize(px, scratch);
  r.dh_z = core::analysis::summarize(z, scratch);
  r.interior = regions[int(Region::Interior)].finish(scratch);
  r.edge = regions[int(Region::Edge)].finish(scratch);
  r.elsewhere = regions[int(Region::Elsewhere)].finish(scratch);
  r.all = all.finish(scratch);
  return r;
}

}  // namespace hal::sim
