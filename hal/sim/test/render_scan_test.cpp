// The renderer against Camera::project() (targets) and the scanner against the scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "hal/sim/simulator.hpp"
#include "hal/sim/texture_synth.hpp"

using namespace hal::sim;
using core::geometry::Pixel;
using core::geometry::Vec3;

namespace {

SimConfig small_config() {
  SimConfig c;
  c.width = 640;
  c.height = 480;
  c.blur = c.sensor_noise = c.illumination = c.jpeg = false;
  c.scan_points = 20000;
  return c;
}

// Centroid of the darkness (white - I) in a disc of radius r around (u0, v0).
Pixel dark_centroid(const cv::Mat& img, double u0, double v0, double r) {
  double sw = 0, su = 0, sv = 0;
  for (int v = int(v0 - r) - 1; v <= int(v0 + r) + 1; ++v)
    for (int u = int(u0 - r) - 1; u <= int(u0 + r) + 1; ++u) {
      if (std::hypot(u - u0, v - v0) > r) continue;
      const double w = std::max(0.0, double(kTargetWhite) - img.at<float>(v, u));
      sw += w, su += w * u, sv += w * v;
    }
  return {su / sw, sv / sw};
}

void check_targets(const SimConfig& c, double delta_mm) {
  SimConfig cfg = c;
  cfg.loads_mm = {0.0, delta_mm};
  Simulator sim(cfg);
  ASSERT_TRUE(Simulator::validate(cfg).ok());
  const Vec3 cam_local = sim.camera().center() - cfg.origin;
  Scene& scene = sim.scene();
  scene.set_delta(delta_mm * 1e-3);
  cv::Mat img;
  Renderer(cfg.supersample, 2).render(sim.camera(), cam_local, scene, img);
  const BeamTruth truth = sim.truth();
  int seen = 0;
  double worst = 0;
  for (const auto& m : beam_targets(cfg.beam)) {
    Pixel px;
    ASSERT_TRUE(sim.camera().project(truth.world(m, 1), px));
    if (!sim.camera().inside(px, 30)) continue;
    const Pixel c = dark_centroid(img, px.u, px.v, 14.0);
    EXPECT_NEAR(c.u, px.u, 0.05) << "target " << m.transpose();
    EXPECT_NEAR(c.v, px.v, 0.05) << "target " << m.transpose();
    worst = std::max({worst, std::abs(c.u - px.u), std::abs(c.v - px.v)});
    ++seen;
  }
  EXPECT_GE(seen, 4);
  testing::Test::RecordProperty("worst_target_offset_px", std::to_string(worst));
}

}  // namespace

TEST(Render, TargetCentroidsLandWhereTheCameraProjects) {
  check_targets(small_config(), 12.099);
}

TEST(Render, PinholeAndNationalGridOrigin) {
  SimConfig c = small_config();
  c.camera_model = CameraModel::Pinhole;
  c.origin = Vec3(512345.678, 5012345.678, 210.0);
  check_targets(c, 7.96);
}

TEST(Scan, PointsOnSurfacesAndMixedReturnsAtEdges) {
  SimConfig c = small_config();
  c.pixel_angle_arcsec = 90;  // wide view: beam edges, supports and wall
  c.range_sigma_mm = 0;
  c.loads_mm = {12.099};
  Simulator sim(c);
  Scene& scene = sim.scene();
  scene.set_delta(0.012099);
  core::io::PointCloud cloud(sim.scanner().grid().size());
  const ScanStats st = sim.scanner().scan(scene, 1, cloud);
  ASSERT_GT(st.points, 15000u);
  EXPECT_EQ(st.points, cloud.points.size());
  EXPECT_EQ(cloud.origin, c.origin);
  size_t exact = 0, off = 0, beam = 0;
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    const Vec3 p = cloud.points[i].cast<double>();
    const double r = p.norm();
    const Hit h = scene.trace(Vec3::Zero(), p / r);
    ASSERT_NE(h.surface, Surface::None);
    beam += h.surface == Surface::Beam;
    if (std::abs(r - h.t) < 2e-6) ++exact;
    else {
      ++off;  // a mixed return: between the beam (front-most) and the wall (farthest)
      EXPECT_GT(r, scene.beam_centre().y() - 0.01);
      EXPECT_LT(r, std::hypot(scene.wall_y(), 1.0));
    }
  }
  EXPECT_GT(beam, 2000u);
  EXPECT_GT(off, 50u);
  EXPECT_LE(off, st.mixed);
  EXPECT_GT(exact, st.points * 9 / 10);
}

TEST(Scan, RangeNoiseHasTheConfiguredSigma) {
  SimConfig c = small_config();
  c.range_sigma_mm = 1.5;
  Simulator sim(c);
  core::io::PointCloud cloud(sim.scanner().grid().size());
  const ScanStats st = sim.scanner().scan(sim.scene(), 7, cloud);
  double s2 = 0;
  size_t n = 0;
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    const Vec3 p = cloud.points[i].cast<double>();
    const Hit h = sim.scene().trace(Vec3::Zero(), p.normalized());
    if (h.surface != Surface::Beam) continue;
    const double e = p.norm() - h.t;
    if (std::abs(e) > 0.01) continue;  // mixed
    s2 += e * e, ++n;
  }
  ASSERT_GT(n, 5000u) << st.points;
  EXPECT_NEAR(std::sqrt(s2 / n) * 1e3, 1.5, 0.06);
}
