// The simulator's bundles: files exist, epoch.json reads back through core::io with the same
// camera, the scan reads back, truth.json gives the same truth.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/io/epoch_bundle.hpp"
#include "core/io/point_cloud.hpp"
#include "hal/sim/simulator.hpp"

using namespace hal::sim;
using core::geometry::Pixel;
using core::geometry::Vec3;
namespace fs = std::filesystem;

namespace {

SimConfig tiny_config() {
  SimConfig c;
  c.width = 320;
  c.height = 240;
  c.pixel_angle_arcsec = 120;
  c.supersample = 2;
  c.scan_points = 5000;
  c.origin = Vec3(512345.678, 5012345.678, 210.0);
  return c;
}

fs::path fresh_dir(const char* name) {
  const fs::path d = fs::path(RGBDMON_BINARY_DIR) / "tests" / "sim_out" / name;
  fs::remove_all(d);
  return d;
}

void check_bundles(const SimConfig& c, const fs::path& out) {
  Simulator sim(c);
  std::vector<EpochReport> reports;
  const auto s = sim.run(out, reports);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(reports.size(), c.loads_mm.size());
  for (size_t i = 0; i < reports.size(); ++i) {
    const fs::path dir = out / ("epoch-0" + std::to_string(i));
    const fs::path image = dir / (c.jpeg ? "image.jpg" : "image.png");
    ASSERT_TRUE(fs::exists(image)) << image;
    auto meta = core::io::read_epoch_meta(dir);
    ASSERT_TRUE(meta.ok()) << meta.message();
    EXPECT_EQ(meta->image_file, image);
    EXPECT_EQ(std::string(meta->camera.model_name()), std::string(sim.camera().model_name()));
    EXPECT_LT((meta->camera.center() - sim.camera().center()).norm(), 1e-9);
    EXPECT_LT((meta->station - c.origin).norm(), 1e-9);
    for (const Pixel px : {Pixel{0, 0}, Pixel{160.25, 100.5}, Pixel{319, 239}})
      EXPECT_LT((meta->camera.ray(px) - sim.camera().ray(px)).norm(), 1e-14);
    ASSERT_TRUE(meta->range_sigma_mm.has_value());
    EXPECT_EQ(*meta->range_sigma_mm, c.range_sigma_mm);
    ASSERT_EQ(meta->sensors.size(), 1u);
    EXPECT_EQ(meta->sensors[0].id, "LVDT1");
    ASSERT_TRUE(meta->sensors[0].reading_mm.has_value());
    EXPECT_NEAR(*meta->sensors[0].reading_mm, c.loads_mm[i], 0.01);
    core::io::PointCloud cloud(sim.scanner().grid().size());
    cloud.origin = c.origin;
    const auto rs = core::io::read_point_cloud(meta->scan_file, cloud);
    ASSERT_TRUE(rs.ok()) << rs.message();
    EXPECT_EQ(cloud.points.size(), reports[i].scan.points);
  }
  auto truth = BeamTruth::load(out / "truth.json");
  ASSERT_TRUE(truth.ok()) << truth.message();
  const BeamTruth mine = sim.truth();
  ASSERT_EQ(truth->epochs(), mine.epochs());
  const Vec3 p = mine.world({-0.43, 0.1}, 0);
  EXPECT_EQ(truth->displacement(p, 0, 3), mine.displacement(p, 0, 3));
}

}  // namespace

TEST(Bundle, PixelAngleWithOffsetForm) {
  SimConfig c = tiny_config();
  c.camera_offset_form = true;
  check_bundles(c, fresh_dir("offset_form"));
}

TEST(Bundle, PinholeCleanPng) {
  SimConfig c = tiny_config();
  c.camera_model = CameraModel::Pinhole;
  c.blur = c.sensor_noise = c.illumination = c.jpeg = false;
  check_bundles(c, fresh_dir("pinhole"));
}

TEST(Bundle, DeterministicWhateverTheThreadCount) {
  SimConfig c = tiny_config();
  c.loads_mm = {5.0};
  c.threads = 1;
  Simulator a(c);
  c.threads = 2;
  Simulator b(c);
  ASSERT_TRUE(a.write_epoch(0, fresh_dir("det1")).ok());
  ASSERT_TRUE(b.write_epoch(0, fresh_dir("det2")).ok());
  EXPECT_EQ(cv::norm(a.image(), b.image(), cv::NORM_INF), 0.0);
  ASSERT_EQ(a.cloud().points.size(), b.cloud().points.size());
  for (size_t i = 0; i < a.cloud().points.size(); ++i) ASSERT_EQ(a.cloud().points[i], b.cloud().points[i]);
}

TEST(Bundle, RejectsBadConfiguration) {
  SimConfig c = tiny_config();
  c.loads_mm.clear();
  EXPECT_FALSE(Simulator::validate(c).ok());
  c = tiny_config();
  c.width = 0;
  const auto s = Simulator::validate(c);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("image size"), std::string::npos);
}

namespace {
std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST(Bundle, EveryEpochHasItsOwnNoiseAndTimeEvenAtTheSameLoad) {
  // the appliance's cycle repeats the loads (`run --board sim --loads 0`): epoch 2 of the
  // same load is not epoch 1 again
  SimConfig c = tiny_config();
  c.loads_mm = {0};
  Simulator sim(c);
  const fs::path a = fresh_dir("fresh_a"), b = fresh_dir("fresh_b");
  auto ra = sim.write_epoch(0, a);
  ASSERT_TRUE(ra.ok());
  const cv::Mat first = sim.image().clone();
  auto rb = sim.write_epoch(0, b);
  ASSERT_TRUE(rb.ok());
  EXPECT_EQ(ra->serial, 0);
  EXPECT_EQ(rb->serial, 1);
  EXPECT_GT(cv::norm(first, sim.image(), cv::NORM_L1), 0.0) << "new sensor noise";
  EXPECT_NE(ra->lvdt_mm, rb->lvdt_mm);
  auto ma = core::io::read_epoch_meta(a), mb = core::io::read_epoch_meta(b);
  ASSERT_TRUE(ma.ok() && mb.ok());
  EXPECT_NE(ma->time, mb->time);
  EXPECT_NE(ma->epoch, mb->epoch);
  EXPECT_NE(file_text(a / "epoch.json"), file_text(b / "epoch.json"));
}

TEST(Bundle, PointingErrorAndZoomAreStatedInEpochJson) {
  SimConfig c = tiny_config();
  c.loads_mm = {0, 5};
  c.pointing_deg = 0.3;
  c.zoom_change = 0.02;
  c.camera_offset_form = true;
  Simulator sim(c);
  const fs::path out = fresh_dir("pointing");
  std::vector<EpochReport> reports;
  ASSERT_TRUE(sim.run(out, reports).ok());
  for (int i = 0; i < 2; ++i) {
    const Pointing p = reports[size_t(i)].pointing;
    EXPECT_NEAR(std::hypot(p.hz_deg - kTelescopeHzDeg, p.v_deg - kTelescopeVDeg), 0.3, 1e-9);
    EXPECT_EQ(p.zoom, i == 0 ? 1.0 : 1.02);
    auto meta = core::io::read_epoch_meta(out / ("epoch-0" + std::to_string(i)));
    ASSERT_TRUE(meta.ok()) << meta.message();
    const core::geometry::Camera stated = make_camera(c, p);
    EXPECT_LT((meta->camera.center() - stated.center()).norm(), 1e-9);
    for (const Pixel px : {Pixel{0, 0}, Pixel{160.25, 100.5}, Pixel{319, 239}})
      EXPECT_LT((meta->camera.ray(px) - stated.ray(px)).norm(), 1e-12);
  }
  EXPECT_NE(reports[0].pointing.hz_deg, reports[1].pointing.hz_deg);
}

TEST(Bundle, CalibrationResidualRoundTrip) {
  const CalibrationResidual r(0.6, -0.4, 1.5, 2592, 1944);
  for (const Pixel p : {Pixel{0, 0}, Pixel{1295.5, 971.5}, Pixel{2591, 1943}, Pixel{100.25, 1800.75}}) {
    const Pixel s = r.to_stated(p), back = r.to_rendered(s);
    EXPECT_NEAR(back.u, p.u, 1e-9);
    EXPECT_NEAR(back.v, p.v, 1e-9);
  }
  const Pixel corner = r.to_stated({2591, 1943});
  // the corner pixel's centre is half a pixel inside the half diagonal R
  const double q = std::hypot(1295.5, 971.5) / (0.5 * std::hypot(2592.0, 1944.0));
  EXPECT_NEAR(std::hypot(corner.u - 2591 - 0.6, corner.v - 1943 + 0.4), 1.5 * q * q * q, 1e-9);
}

TEST(Bundle, SceneTruthReadsBackAndCoversEveryPixel) {
  SimConfig c = tiny_config();
  c.loads_mm = {0, 5, 10};
  c.occluder_epoch = 1;
  c.calib_dcx_px = 0.5;
  c.shadow = true;
  Simulator sim(c);
  const fs::path out = fresh_dir("scene_truth");
  std::vector<EpochReport> reports;
  ASSERT_TRUE(sim.run(out, reports).ok());
  EXPECT_FALSE(reports[0].occluded);
  EXPECT_TRUE(reports[1].occluded);
  auto loaded = SceneTruth::load(out / "truth.json");
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  const SceneTruth mine = sim.scene_truth();
  auto meta = core::io::read_epoch_meta(out / "epoch-00");
  ASSERT_TRUE(meta.ok());
  sim.scene().set_delta(0);  // the reference epoch's scene
  sim.scene().set_occluder(false);
  size_t regions[3] = {0, 0, 0};
  for (int v = 0; v < 240; v += 6)
    for (int u = 0; u < 320; u += 6) {
      const PointTruth a = loaded->at(meta->camera, {double(u), double(v)}, 0, 2, 0.005);
      const PointTruth b = mine.at(meta->camera, {double(u), double(v)}, 0, 2, 0.005);
      ASSERT_TRUE(a.hit) << u << " " << v;
      EXPECT_EQ(a.surface, b.surface);
      EXPECT_EQ(a.region, b.region);
      EXPECT_LT((a.displacement - b.displacement).norm(), 1e-12);
      // the surface the renderer's ray meets is the truth's
      const Vec3 o = meta->camera.center() - c.origin;
      const Vec3 d = sim.calibration_residual().ray(meta->camera, {double(u), double(v)});
      EXPECT_EQ(sim.scene().trace(o, d).surface == Surface::Beam, a.surface == Surface::Beam) << u << " " << v;
      ++regions[int(a.region)];
      if (a.surface != Surface::Beam) {
        EXPECT_EQ(a.displacement.norm(), 0.0);
      }
    }
  EXPECT_GT(regions[int(Region::Interior)], 100u);
  EXPECT_GT(regions[int(Region::Edge)], 10u);
  EXPECT_GT(regions[int(Region::Elsewhere)], 100u);
}
