// The bundle importer takes a Trimble JobXML export (job .jxl + image + scan) once, when it
// is complete and has settled, as a contract bundle with its epoch.json written in the store.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "core/io/epoch_bundle.hpp"
#include "core/io/image_file.hpp"
#include "core/io/point_cloud.hpp"
#include "hal/import/test/import_rig.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const char kJob[] = R"(<?xml version="1.0" encoding="UTF-8"?>
<JOBFile jobName="BRIDGE" version="5.3">
 <FieldBook>
  <PointRecord ID="10" TimeStamp="2026-01-01T10:00:00"><Name>S1</Name><Deleted>false</Deleted>
   <Grid><North>200.0</North><East>100.0</East><Elevation>10.0</Elevation></Grid></PointRecord>
  <StationRecord ID="11" TimeStamp="2026-01-01T10:01:00"><StationName>S1</StationName>
   <TheodoliteHeight>1.5</TheodoliteHeight></StationRecord>
  <CameraRecord ID="20" TimeStamp="2026-01-01T10:02:00"><X0>0</X0><Y0>0</Y0><CK>40</CK><S0>0</S0>
   <PixelSizeX>0.004</PixelSizeX><PixelSizeY>0.004</PixelSizeY><PixelCountX>64</PixelCountX>
   <PixelCountY>48</PixelCountY></CameraRecord>
  <ImageRecord ID="30" TimeStamp="2026-01-01T10:03:00"><StationID>11</StationID><CameraID>20</CameraID>
   <FileName>Bridge Files\image.png</FileName><HorizontalAngle>0</HorizontalAngle><VerticalAngle>90</VerticalAngle>
   <Width>64</Width><Height>48</Height></ImageRecord>
  <ScanningRecord ID="31" TimeStamp="2026-01-01T10:04:00"><StationID>11</StationID><Type>ScanRectangle</Type>
   <FileName>Bridge Files\scan.pts</FileName><NumberOfPoints>3</NumberOfPoints></ScanningRecord>
 </FieldBook>
</JOBFile>
)";

void write(const fs::path& f, std::string_view s) {
  fs::create_directories(f.parent_path());
  std::ofstream(f, std::ios::binary).write(s.data(), std::streamsize(s.size()));
}

// An export as the field software writes it: the job file, then its files folder.
void write_export(const fs::path& dir, bool with_scan) {
  write(dir / "Bridge.jxl", kJob);
  cv::imwrite((dir / "Bridge Files" / "image.png").string(), cv::Mat(48, 64, CV_8U, cv::Scalar(128)));
  if (with_scan) write(dir / "Bridge Files" / "scan.pts", "3\n100 210 11.5 0\n100.1 210 11.5 0\n100 210 11.6 0\n");
}

TEST(JobXmlImport, ExportIsTakenOnceAsAContractBundle) {
  rgbdmon_test::ImportRig rig;
  const fs::path &watch = rig.watch, &store = rig.store;
  auto& clock = rig.clock;
  auto& imp = rig.imp;
  fs::create_directories(watch / "e1" / "Bridge Files");  // the image folder exists first
  ASSERT_TRUE(imp.open());
  EXPECT_TRUE(rig.polls_nothing_with_problem("no epoch.json and no .jxl job file"));

  write_export(watch / "e1", false);  // the scan is not there yet
  clock.advance(1s);
  EXPECT_TRUE(rig.polls_nothing_with_problem("ScanningRecord 31 file does not exist"));

  write_export(watch / "e1", true);
  auto r = imp.poll();  // complete: the settle time starts
  ASSERT_TRUE(r);
  EXPECT_FALSE(*r);
  EXPECT_TRUE(imp.problems().empty());
  clock.advance(150ms);
  r = imp.poll();
  ASSERT_TRUE(r);
  ASSERT_TRUE(*r);
  EXPECT_EQ(**r, store / "e1");
  EXPECT_FALSE(fs::exists(watch / "e1"));
  EXPECT_FALSE(fs::exists(store / ".e1.partial"));

  auto meta = core::io::read_epoch_meta(store / "e1");
  ASSERT_TRUE(meta) << meta.message();
  EXPECT_EQ(meta->epoch, "e1");
  EXPECT_EQ(meta->image_file, store / "e1" / "Bridge Files" / "image.png");
  EXPECT_EQ(meta->scan_file, store / "e1" / "Bridge Files" / "scan.pts");
  EXPECT_DOUBLE_EQ(meta->station.x(), 100.0);
  EXPECT_DOUBLE_EQ(meta->station.y(), 200.0);
  EXPECT_DOUBLE_EQ(meta->station.z(), 11.5);
  EXPECT_EQ(meta->camera.width(), 64);
  EXPECT_STREQ(meta->camera.model_name(), "pixel-angle");
  // the principal point looks due North, horizontally: a point 10 m North is at the centre
  core::geometry::Pixel px;
  ASSERT_TRUE(meta->camera.project(core::geometry::Vec3(100.0, 210.0, 11.5), px));
  EXPECT_NEAR(px.u, 31.5, 1e-6);
  EXPECT_NEAR(px.v, 23.5, 1e-6);
  cv::Mat grey;
  ASSERT_TRUE(core::io::read_grey_image(meta->image_file, grey));
  core::io::PointCloud cloud(16);
  cloud.origin = meta->station;
  ASSERT_TRUE(core::io::read_point_cloud(meta->scan_file, cloud));
  EXPECT_EQ(cloud.points.size(), 3u);

  clock.advance(1s);
  r = imp.poll();  // taken once
  ASSERT_TRUE(r);
  EXPECT_FALSE(*r);
}

TEST(JobXmlImport, MalformedJobStaysAndIsReportedWithItsLine) {
  rgbdmon_test::ImportRig rig;
  const fs::path& watch = rig.watch;
  auto& clock = rig.clock;
  auto& imp = rig.imp;
  write_export(watch / "e2", true);
  std::string broken = kJob;
  broken.replace(broken.find("</CK>"), 5, "</Ck>");
  write(watch / "e2" / "Bridge.jxl", broken);
  ASSERT_TRUE(imp.open());
  for (int i = 0; i < 3; ++i) {
    auto r = imp.poll();
    ASSERT_TRUE(r);
    EXPECT_FALSE(*r);
    clock.advance(1s);
  }
  ASSERT_EQ(imp.problems().size(), 1u);
  EXPECT_NE(imp.problems()[0].find("Bridge.jxl:8:"), std::string::npos) << imp.problems()[0];
  EXPECT_NE(imp.problems()[0].find("</Ck> does not close <CK>"), std::string::npos) << imp.problems()[0];
  EXPECT_TRUE(fs::exists(watch / "e2" / "Bridge.jxl"));
}

}  // namespace
