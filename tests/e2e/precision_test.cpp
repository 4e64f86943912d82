// The measurement core's precision and integrity, end to end, on the simulated beam at 5 m
// with realistic noise (blur, sensor noise, JPEG, illumination change between epochs,
// 1.5 mm range noise, mixed returns), every load step against the unloaded reference.
// Precision (beam interior, >= 5 mm inside its outline): enough accepted features, the dh
// residual sd and the sub-pixel position error median near the figures docs/precision.md
// publishes, the LVDT matched, sigma_dh honest (residual / sigma has unit spread within a
// factor). Integrity (every reported row, wherever it lies: interior, edge, supports, wall,
// pole): |dh residual| / sigma_dh < 5 for >= 99.9 % of the rows, and no row wrong by more
// than 1 mm whose sigma says otherwise.
// The kind simulator (speckle, no pointing error, the stated camera) and the harder
// variants of issue 12 (natural wood, cast shadows that move, pointing errors, a calibration
// residual, an occluding pole in one epoch, zoom). The bundles go through the files (JPEG,
// binary PLY, epoch.json) exactly as in the field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <utility>
#include <vector>
#include <filesystem>
#include <optional>

#include "core/pipeline/epoch_processor.hpp"
#include "hal/sim/simulator.hpp"
#include "hal/sim/truth_evaluation.hpp"
#include "tests/e2e/harder_sim.hpp"
#include "tests/core/pipeline/loaded_epoch.hpp"

namespace fs = std::filesystem;

namespace {

using rgbdmon_test::LoadedEpoch;
using rgbdmon_test::load_epoch;

struct Bounds {
  size_t min_on_beam = 0;       // interior points
  double max_sd_mm = 0;         // interior dh residual sd
  double max_px_median = 0;     // interior sub-pixel position error, median
  double max_abs_dh_mm = 1.0;   // interior
  double max_mean_mm = 0.02;    // |mean dh residual|, interior
  size_t min_lvdt_features = 50;
  double max_lvdt_mm = 0.1;
  bool print_without_integrity = false;  // also print the rows as they were before the integrity checks
  // rows with |dh residual| / sigma >= 5, of all rows: the claim is 0.001 (99.9 % below);
  // the variants set it near their figure (0.0002: one or two rows of 7,000-13,000)
  double max_z_over_fraction = 0.001;
  size_t max_confident_wrong = 0;
};

// Chebyshev distance (px, up to `reach`) from pixel `px` of `cam` to the nearest pixel that
// sees another surface than `px` does in epoch `epoch`; reach + 1 when none is that near.
int other_surface_px(const hal::sim::SceneTruth& truth, const core::geometry::Camera& cam,
                     const core::geometry::Pixel& px, int epoch, int reach) {
  const auto centre = truth.at(cam, px, epoch, epoch, 0.005).surface;
  for (int r = 1; r <= reach; ++r)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; dx += (std::abs(dy) == r ? 1 : 2 * r))
        if (truth.at(cam, {px.u + dx, px.v + dy}, epoch, epoch, 0.005).surface != centre) return r;
  return reach + 1;
}

// The rows with the largest |dh residual| / sigma, for the figures (what limits integrity):
// where they are (surface, distance to another surface in either epoch), the scan's range
// spread under the subset (+-radius px) in either epoch, the match (ZNCC, sigma, warp).
void print_worst(const hal::sim::SceneTruth& truth, const core::geometry::Camera& ref_cam,
                 const core::geometry::Camera& cur_cam, const core::pipeline::EpochResult& result, int k,
                 const core::fusion::DepthFusion& ref_fusion, const core::fusion::DepthFusion& cur_fusion,
                 int radius) {
  std::vector<std::pair<double, size_t>> z;
  for (size_t i = 0; i < result.points.size(); ++i) {
    const auto& p = result.points[i];
    const auto t = truth.at(ref_cam, {p.ref_u, p.ref_v}, 0, k, 0.005);
    const double res = p.d_mm.z() - t.displacement.z() * 1e3;
    z.emplace_back(std::abs(res) / p.sigma_dh_mm, i);
  }
  std::sort(z.begin(), z.end(), std::greater<>());
  for (size_t j = 0; j < std::min<size_t>(12, z.size()); ++j) {
    const auto& p = result.points[z[j].second];
    const auto t = truth.at(ref_cam, {p.ref_u, p.ref_v}, 0, k, 0.005);
    // where the error is: the current pixel (matching) or the 3D points (the D of either epoch)
    core::geometry::Pixel cur_true{NAN, NAN};
    truth.project(cur_cam, t.ref_world + t.displacement, cur_true);
    const double ref_err_mm = (p.ref_world - t.ref_world).norm() * 1e3;
    const double cur_err_mm = (p.cur_world - (t.ref_world + t.displacement)).norm() * 1e3;
    const int ref_edge = other_surface_px(truth, ref_cam, {p.ref_u, p.ref_v}, 0, 40);
    const int cur_edge = other_surface_px(truth, cur_cam, {p.cur_u, p.cur_v}, k, 40);
    double rlo = NAN, rhi = NAN, clo = NAN, chi = NAN;
    ref_fusion.range_span(p.ref_u, p.ref_v, radius, rlo, rhi);
    cur_fusion.range_span(p.cur_u, p.cur_v, radius, clo, chi);
    std::printf("[ worst   ]   z %.1f at ref (%.0f, %.0f) %s surface %d: dh %.4f true %.4f sigma %.4f mm, zncc %.4f, "
                "support %d/%d; cur pixel off (%.3f, %.3f) px, sigma (%.3f, %.3f) px, warp (%.4f %.4f %.4f %.4f); "
                "3D off %.2f (ref) %.2f (cur) mm; other surface %d (ref) %d (cur) px; range spread %.1f (ref) "
                "%.1f (cur) mm; flag '%s'\n",
                z[j].first, p.ref_u, p.ref_v, hal::sim::to_string(t.region), int(t.surface), p.d_mm.z(),
                t.displacement.z() * 1e3, p.sigma_dh_mm, p.zncc, p.ref_support, p.cur_support, p.cur_u - cur_true.u,
                p.cur_v - cur_true.v, p.sigma_u, p.sigma_v, p.affine[0], p.affine[1], p.affine[2], p.affine[3],
                ref_err_mm, cur_err_mm, ref_edge, cur_edge, (rhi - rlo) * 1e3, (chi - clo) * 1e3,
                core::displacement::to_string(p.flag));
  }
}

void print_region(const char* name, const hal::sim::RegionScore& g) {
  std::printf("[ figures ]   %-9s %6zu rows, %4zu flagged (%zu of them >= 5 sigma), dh residual sd %.4f max|.| %.3f mm, "
              "|res|/sigma>=5: %zu, wrong>1mm: %zu, both: %zu\n",
              name, g.rows, g.flagged, g.flagged_z_over, g.dh_mm.sd, g.max_abs_dh_mm, g.z_over_limit, g.wrong_over_1mm,
              g.confident_wrong);
}

void run_beam(const hal::sim::SimConfig& sc, const fs::path& dir, const Bounds& b) {
  ASSERT_TRUE(hal::sim::Simulator::validate(sc).ok());
  hal::sim::Simulator sim(sc);
  std::vector<hal::sim::EpochReport> reports;
  ASSERT_TRUE(sim.run(dir, reports).ok());
  const hal::sim::SceneTruth truth = sim.scene_truth();

  core::pipeline::ProcessorConfig cfg;
  cfg.capacities.max_width = sc.width;
  cfg.capacities.max_height = sc.height;
  cfg.capacities.max_points = 600000;
  cfg.matcher.threads = 2;
  core::pipeline::EpochProcessor proc(cfg);
  core::pipeline::EpochResult result;
  proc.reserve(result);

  LoadedEpoch ref(600000), cur(600000);
  ASSERT_NO_FATAL_FAILURE(load_epoch(dir / "epoch-00", ref));
  ASSERT_TRUE(proc.set_reference(ref.input()).ok());
  core::fusion::DepthFusion ref_fusion(cfg.fusion, cfg.capacities);  // for the [ worst ] lines
  ASSERT_TRUE(ref_fusion.build(ref.meta.camera, ref.cloud).ok());
  std::optional<core::pipeline::EpochProcessor> before;  // the integrity checks off, for the figures
  if (b.print_without_integrity) {
    core::pipeline::ProcessorConfig off = cfg;
    off.integrity = false;
    before.emplace(off);
    ASSERT_TRUE(before->set_reference(ref.input()).ok());
  }
  for (size_t k = 1; k < sc.loads_mm.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "epoch-%02zu", k);
    ASSERT_NO_FATAL_FAILURE(load_epoch(dir / name, cur));
    if (before) {
      core::pipeline::EpochResult old;
      before->reserve(old);
      ASSERT_TRUE(before->process(cur.input(), old).ok());
      const auto r = hal::sim::evaluate_against_truth(
          truth, ref.meta.camera, cur.meta.camera,
          std::span<const core::displacement::PointDisplacement>(old.points.data(), old.points.size()), 0, int(k));
      std::printf("[ figures ] load %.3f mm, without the integrity checks: %zu points\n", sc.loads_mm[k], r.points);
      print_region("interior", r.interior);
      print_region("edge", r.edge);
      print_region("elsewhere", r.elsewhere);
      print_region("all", r.all);
    }
    auto st = proc.process(cur.input(), result);
    ASSERT_TRUE(st.ok()) << st.message();
    const auto r = hal::sim::evaluate_against_truth(
        truth, ref.meta.camera, cur.meta.camera,
        std::span<const core::displacement::PointDisplacement>(result.points.data(), result.points.size()), 0,
        int(k));
    std::printf("[ figures ] load %.3f mm%s: %zu points, %zu in the interior; dh residual mean %.4f sd %.4f max|.| "
                "%.4f mm; sub-pixel error median %.4f px; residual/sigma sd %.3f; LVDT residual %.4f mm; "
                "%d integrity-rejected, %d flagged\n",
                sc.loads_mm[k], reports[k].occluded ? " (pole in front)" : "", r.points, r.on_beam, r.dh_mm.mean,
                r.dh_mm.sd, r.max_abs_dh_mm, r.px_error.median, r.dh_z.sd,
                result.lvdt.empty() ? NAN : result.lvdt[0].residual_mm, result.integrity_rejected, result.flagged);
    print_region("interior", r.interior);
    print_region("edge", r.edge);
    print_region("elsewhere", r.elsewhere);
    print_region("all", r.all);
    const char* what = name;
    EXPECT_GE(r.on_beam, b.min_on_beam) << what;
    EXPECT_LE(r.dh_mm.sd, b.max_sd_mm) << what;
    EXPECT_LE(r.max_abs_dh_mm, b.max_abs_dh_mm) << what;
    EXPECT_LE(r.px_error.median, b.max_px_median) << what;
    EXPECT_LT(std::abs(r.dh_mm.mean), b.max_mean_mm) << "no bias in dh, " << what;
    // honest uncertainty: normalised residuals spread like N(0, 1) within a factor 1.5
    EXPECT_GT(r.dh_z.sd, 1 / 1.5) << what;
    EXPECT_LT(r.dh_z.sd, 1.5) << what;
    // integrity, every row: |error| / sigma < 5 for >= 99.9 %, no confident wrong row
    EXPECT_EQ(r.no_truth, 0u) << what;
    EXPECT_LE(double(r.all.z_over_limit), b.max_z_over_fraction * double(r.all.rows)) << what;
    EXPECT_LE(r.all.confident_wrong, b.max_confident_wrong) << what;
    // a flagged row's sigma covers its error, and the result counts the flagged rows
    EXPECT_EQ(r.all.flagged_z_over, 0u) << what;
    size_t flags = 0;
    for (const auto& p : result.points) flags += p.flag != core::displacement::PointFlag::None;
    EXPECT_EQ(size_t(result.flagged), flags) << what;
    if (r.all.z_over_limit > 0) print_worst(truth, ref.meta.camera, cur.meta.camera, result, int(k), ref_fusion, proc.fusion(),
                                          cfg.matcher.subset_radius);
    // the contact reference: features at the LVDT agree with it (the simulated LVDT has
    // 0.002 mm noise); the seed paper reached about +-1 mm
    ASSERT_EQ(result.lvdt.size(), 1u);
    EXPECT_GT(result.lvdt[0].features, int(b.min_lvdt_features)) << what;
    EXPECT_LT(std::abs(result.lvdt[0].residual_mm), b.max_lvdt_mm) << what;
  }
}

fs::path scratch(const char* name) {
  const fs::path d = fs::temp_directory_path() / (std::string("rgbdmon-e2e-") + name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

using rgbdmon_test::harder;  // tests/e2e/harder_sim.hpp

}  // namespace

TEST(Precision, SimulatedSx10BeamAt5m) {
  hal::sim::SimConfig sc;  // defaults: 2592x1944, 18.3", 5 m, 300k points, 1.5 mm, JPEG 92, all noise on
  const fs::path dir = scratch("sx10");
  Bounds b;
  // measured (docs/precision.md): 3901-3981 interior rows, sd 0.0059-0.0062 mm, max|res|
  // 0.028-0.092 mm; 0 of 12,856-13,173 rows >= 5 sigma (213-256 flagged `warp`)
  b.min_on_beam = 3500;
  b.max_sd_mm = 0.008;
  b.max_px_median = 0.013;  // measured 0.0097-0.0100 px
  b.max_abs_dh_mm = 0.12;
  b.max_z_over_fraction = 0.0002;
  run_beam(sc, dir, b);
  fs::remove_all(dir);
}

TEST(Precision, PinholeCameraAtNationalGridCoordinates) {
  // a smaller pinhole camera far from the origin: the same method, the other camera model,
  // coordinates that float could not hold
  hal::sim::SimConfig sc;
  sc.camera_model = hal::sim::CameraModel::Pinhole;
  sc.width = 1296;
  sc.height = 972;
  sc.pixel_angle_arcsec = 36.6;
  sc.scan_points = 150000;
  sc.origin = core::geometry::Vec3(512345.678, 5012345.678, 210.0);
  sc.loads_mm = {0, 7.960};
  const fs::path dir = scratch("pinhole");
  Bounds b;
  // measured: 3853 interior rows, sd 0.0072 mm, max|res| 0.041 mm; 1 of 12,492 rows >= 5 sigma
  b.min_on_beam = 3400;
  b.max_sd_mm = 0.0093;
  b.max_px_median = 0.05;
  b.max_abs_dh_mm = 0.054;
  b.max_z_over_fraction = 0.0002;
  run_beam(sc, dir, b);
  fs::remove_all(dir);
}

TEST(Precision, HarderSx10WoodShadowPointingCalibrationPole) {
  const hal::sim::SimConfig sc = harder(hal::sim::SimConfig{});
  const fs::path dir = scratch("harder");
  Bounds b;
  b.print_without_integrity = true;
  // measured: 1002-1514 interior rows, sd 0.0151-0.0180 mm, max|res| 0.075-0.122 mm,
  // median 0.052-0.061 px; 1 / 0 / 0 of 7162-7754 rows >= 5 sigma (13-15 % flagged `warp`)
  b.min_on_beam = 900;
  b.max_sd_mm = 0.021;
  b.max_px_median = 0.07;
  b.max_abs_dh_mm = 0.16;
  b.max_z_over_fraction = 0.0002;
  run_beam(sc, dir, b);
  fs::remove_all(dir);
}

TEST(Precision, HarderPinholeZoom) {
  // the pinhole camera at a quarter of the pixels, zoomed 1 % in the current epoch
  hal::sim::SimConfig sc = harder(hal::sim::SimConfig{});
  sc.camera_model = hal::sim::CameraModel::Pinhole;
  sc.width = 1296;
  sc.height = 972;
  sc.pixel_angle_arcsec = 36.6;
  sc.scan_points = 150000;
  sc.zoom_change = 0.01;
  sc.occluder_epoch = -1;
  sc.loads_mm = {0, 7.960};
  const fs::path dir = scratch("harder-zoom");
  Bounds b;
  b.print_without_integrity = true;
  // measured: 701 interior rows, sd 0.0367 mm, max|res| 0.158 mm, median 0.054 px, 0 of 7508
  // rows >= 5 sigma (361 flagged `warp`)
  b.min_on_beam = 600;
  b.max_sd_mm = 0.045;
  b.max_px_median = 0.07;
  b.max_abs_dh_mm = 0.2;
  b.max_z_over_fraction = 0.0002;
  run_beam(sc, dir, b);
  fs::remove_all(dir);
}
