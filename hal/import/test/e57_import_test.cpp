// The bundle importer takes an E57 file dropped into its directory (one scan, one pinhole
// image) once it is complete and has settled: a contract bundle in the store with the file
// moved into it. A half-copied E57 is not complete (its header's length is not the file's).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>

#include "core/io/e57_writer.hpp"
#include "core/io/epoch_bundle.hpp"
#include "hal/import/test/import_rig.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

core::io::E57Document document() {
  core::io::E57Document doc;
  doc.scans.emplace_back();
  doc.scans[0].name = "scan";
  doc.scans[0].pose.translation = Eigen::Vector3d(100, 200, 10);
  for (int i = 0; i < 50; ++i) doc.scans[0].points.emplace_back(100 + 0.01 * i, 210, 10 + 0.001 * i);
  core::io::E57WriterImage im;
  im.name = "img";
  im.pose.translation = Eigen::Vector3d(100, 200, 10.1);
  // camera looks North: camera z = world y, camera x = world x, camera y = -world h
  Eigen::Matrix3d cam_to_world;
  cam_to_world << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  im.pose.rotation = Eigen::Quaterniond(cam_to_world);
  im.width = 64;
  im.height = 48;
  im.focal_length = 0.01;
  im.pixel_width = im.pixel_height = 1e-4;
  im.principal_x = 31.5;
  im.principal_y = 23.5;
  std::vector<unsigned char> png;
  cv::imencode(".png", cv::Mat(48, 64, CV_8U, cv::Scalar(100)), png);
  im.blob = png;
  im.png = true;
  doc.images.push_back(im);
  return doc;
}

}  // namespace

TEST(E57Import, FileIsTakenOnceAsAContractBundle) {
  rgbdmon_test::ImportRig rig;
  const auto &tmp = rig.tmp;
  const fs::path &watch = rig.watch, &store = rig.store;
  auto& clock = rig.clock;
  auto& imp = rig.imp;
  fs::create_directories(watch);
  ASSERT_TRUE(core::io::write_e57(tmp.file("ep1.e57"), document()));
  // half copied: the first page only
  {
    std::ifstream in(tmp.file("ep1.e57"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(watch / "ep1.e57", std::ios::binary).write(bytes.data(), 1024);
  }
  ASSERT_TRUE(imp.open());
  EXPECT_TRUE(rig.polls_nothing_with_problem("the header gives a length of"));

  fs::copy_file(tmp.file("ep1.e57"), watch / "ep1.e57", fs::copy_options::overwrite_existing);
  auto r = imp.poll();  // complete: the settle time starts
  ASSERT_TRUE(r);
  EXPECT_FALSE(*r);
  EXPECT_TRUE(imp.problems().empty()) << imp.problems()[0];
  clock.advance(150ms);
  r = imp.poll();
  ASSERT_TRUE(r);
  ASSERT_TRUE(*r);
  EXPECT_EQ(**r, (store / "ep1").string());
  EXPECT_FALSE(fs::exists(watch / "ep1.e57"));
  EXPECT_TRUE(fs::exists(store / "ep1" / "source.e57"));
  auto meta = core::io::read_epoch_meta(store / "ep1");
  ASSERT_TRUE(meta) << meta.message();
  EXPECT_STREQ(meta->camera.model_name(), "pinhole");
  EXPECT_EQ(meta->image_file, store / "ep1" / "image.png");
  EXPECT_DOUBLE_EQ(meta->station.y(), 200.0);
  // a point 10 m North of the camera, 0.1 m to the East: right of the principal point
  core::geometry::Pixel px;
  ASSERT_TRUE(meta->camera.project(core::geometry::Vec3(100.1, 210, 10.1), px));
  EXPECT_NEAR(px.u, 31.5 + 100 * 0.01, 1e-6);
  EXPECT_NEAR(px.v, 23.5, 1e-6);
  clock.advance(1s);
  r = imp.poll();  // taken once
  ASSERT_TRUE(r);
  EXPECT_FALSE(*r);
}
