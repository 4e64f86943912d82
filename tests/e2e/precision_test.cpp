// The measurement core's precision goals, end to end, on the simulated 5 MP beam at 5 m with
// realistic noise (blur, sensor noise, JPEG, illumination change between epochs, 1.5 mm
// range noise, mixed returns), every load step against the unloaded reference:
//   >= 3000 accepted features on the beam, dh residual sd <= 0.05 mm, no dh residual above
//   1 mm, sub-pixel position error median <= 0.05 px, the LVDT matched within 0.1 mm,
// and the propagated sigma_dh honest (residual / sigma has unit spread within a factor).
// The bundles go through the files (JPEG, binary PLY, epoch.json) exactly as in the field.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "core/pipeline/epoch_processor.hpp"
#include "hal/sim/simulator.hpp"
#include "hal/sim/truth_evaluation.hpp"
#include "tests/core/pipeline/loaded_epoch.hpp"

namespace fs = std::filesystem;

namespace {

using rgbdmon_test::LoadedEpoch;
using rgbdmon_test::load_epoch;

void run_beam(const hal::sim::SimConfig& sc, const fs::path& dir, size_t min_on_beam, double max_sd_mm,
              double max_px_median) {
  ASSERT_TRUE(hal::sim::Simulator::validate(sc).ok());
  hal::sim::Simulator sim(sc);
  std::vector<hal::sim::EpochReport> reports;
  ASSERT_TRUE(sim.run(dir, reports).ok());
  const hal::sim::BeamTruth truth = sim.truth();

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
  for (size_t k = 1; k < sc.loads_mm.size(); ++k) {
    char name[16];
    std::snprintf(name, sizeof name, "epoch-%02zu", k);
    ASSERT_NO_FATAL_FAILURE(load_epoch(dir / name, cur));
    auto st = proc.process(cur.input(), result);
    ASSERT_TRUE(st.ok()) << st.message();
    const auto r = hal::sim::evaluate_against_truth(
        truth, ref.meta.camera, cur.meta.camera,
        std::span<const core::displacement::PointDisplacement>(result.points.data(), result.points.size()), 0,
        int(k));
    std::printf("[ figures ] load %.3f mm: %zu points, %zu on the beam; dh residual mean %.4f sd %.4f max|.| %.4f mm; "
                "sub-pixel error median %.4f px; residual/sigma sd %.3f; LVDT residual %.4f mm\n",
                sc.loads_mm[k], r.points, r.on_beam, r.dh_mm.mean, r.dh_mm.sd, r.max_abs_dh_mm, r.px_error.median,
                r.dh_z.sd, result.lvdt.empty() ? NAN : result.lvdt[0].residual_mm);
    EXPECT_GE(r.on_beam, min_on_beam) << "load " << sc.loads_mm[k];
    EXPECT_LE(r.dh_mm.sd, max_sd_mm) << "load " << sc.loads_mm[k];
    EXPECT_LE(r.max_abs_dh_mm, 1.0) << "load " << sc.loads_mm[k];
    EXPECT_LE(r.px_error.median, max_px_median) << "load " << sc.loads_mm[k];
    EXPECT_LT(std::abs(r.dh_mm.mean), 0.02) << "no bias in dh, load " << sc.loads_mm[k];
    // honest uncertainty: normalised residuals spread like N(0, 1) within a factor 1.5
    EXPECT_GT(r.dh_z.sd, 1 / 1.5);
    EXPECT_LT(r.dh_z.sd, 1.5);
    // the contact reference: features at the LVDT agree with it (the simulated LVDT has
    // 0.002 mm noise); the seed paper reached about +-1 mm
    ASSERT_EQ(result.lvdt.size(), 1u);
    EXPECT_GT(result.lvdt[0].features, 50);
    EXPECT_LT(std::abs(result.lvdt[0].residual_mm), 0.1) << "load " << sc.loads_mm[k];
  }
}

fs::path scratch(const char* name) {
  const fs::path d = fs::temp_directory_path() / (std::string("rgbdmon-e2e-") + name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST(Precision, SimulatedSx10BeamAt5m) {
  hal::sim::SimConfig sc;  // defaults: 2592x1944, 18.3", 5 m, 300k points, 1.5 mm, JPEG 92, all noise on
  const fs::path dir = scratch("sx10");
  run_beam(sc, dir, 3000, 0.05, 0.05);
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
  run_beam(sc, dir, 800, 0.08, 0.05);
  fs::remove_all(dir);
}
