// The JobXML round trip (issue 11): the simulator's epochs written as Trimble exports (a job
// .jxl with its StationRecord, CameraRecord, ImageRecord and ScanningRecord, the image and the
// scan in the job's files folder) -> `rgbdmon import` -> `rgbdmon process` gives the same
// displacements as processing the simulator's bundles directly. The job describes each epoch's
// pixel-angle camera the way the SX10's calibration does (CK, pixel size, principal point
// offset X0/Y0, the camera's offset S0/C0/Z0 from the instrument centre, the telescope
// angles), so the test checks the import's mapping of every one of those numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "core/geometry/camera.hpp"
#include "core/io/epoch_bundle.hpp"
#include "hal/sim/simulator.hpp"
#include "tests/e2e/run_binary.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kBin = RGBDMON_BINARY_DIR "/bin/rgbdmon";  // import and process

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// One epoch bundle as a Trimble Access export folder: <dir>/Bridge.jxl, <dir>/Bridge Files/.
void bundle_to_job(const fs::path& bundle, const fs::path& dir, const hal::sim::SimConfig& cfg, double hz_tel_deg,
                   double v_tel_deg) {
  auto meta = core::io::read_epoch_meta(bundle);
  ASSERT_TRUE(meta) << meta.message();
  const auto* cam = std::get_if<core::geometry::PixelAngleCamera>(&meta->camera.model());
  ASSERT_NE(cam, nullptr) << "the JobXML round trip needs the simulator's pixel-angle camera";
  const core::geometry::PixelAngleParams& p = cam->params();
  constexpr double kPixelMm = 0.00155;  // the sensor's pixel pitch (any value: CK follows from it)
  const double ck = kPixelMm / std::tan(p.pixel_angle);
  fs::create_directories(dir / "Bridge Files");
  fs::copy_file(meta->image_file, dir / "Bridge Files" / ("image" + meta->image_file.extension().string()));
  fs::copy_file(meta->scan_file, dir / "Bridge Files" / "scan.ply");
  std::ofstream(dir / "Bridge.jxl")
      << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<JOBFile jobName=\"BRIDGE\" version=\"5.3\">\n <FieldBook>\n"
      << "  <PointRecord ID=\"10\"><Name>S1</Name><Deleted>false</Deleted><Grid><North>" << num(meta->station.y())
      << "</North><East>" << num(meta->station.x()) << "</East><Elevation>" << num(meta->station.z())
      << "</Elevation></Grid></PointRecord>\n"
      << "  <StationRecord ID=\"11\"><StationName>S1</StationName><TheodoliteHeight>0</TheodoliteHeight></StationRecord>\n"
      << "  <CameraRecord ID=\"20\"><X0>" << num((p.cx - (p.width - 1) / 2.0) * kPixelMm) << "</X0><Y0>"
      << num((p.cy - (p.height - 1) / 2.0) * kPixelMm) << "</Y0><CK>" << num(ck) << "</CK><S0>"
      << num(cfg.camera_offset_m) << "</S0><C0>" << num(cfg.camera_offset_hz_deg) << "</C0><Z0>"
      << num(cfg.camera_offset_v_deg) << "</Z0><PixelSizeX>" << num(kPixelMm) << "</PixelSizeX><PixelSizeY>"
      << num(kPixelMm) << "</PixelSizeY><PixelCountX>" << p.width << "</PixelCountX><PixelCountY>" << p.height
      << "</PixelCountY></CameraRecord>\n"
      << "  <ImageRecord ID=\"30\" TimeStamp=\"" << meta->time << "\"><StationID>11</StationID><CameraID>20</CameraID>"
      << "<FileName>Bridge Files\\image" << meta->image_file.extension().string() << "</FileName><HorizontalAngle>"
      << num(hz_tel_deg) << "</HorizontalAngle><VerticalAngle>" << num(v_tel_deg) << "</VerticalAngle><Width>"
      << p.width << "</Width><Height>" << p.height << "</Height></ImageRecord>\n"
      << "  <ScanningRecord ID=\"31\"><StationID>11</StationID><Type>ScanRectangle</Type>"
      << "<FileName>Bridge Files\\scan.ply</FileName></ScanningRecord>\n </FieldBook>\n</JOBFile>\n";
  // The job's camera must be the bundle's: principal point, pixel angle, direction, centre.
  EXPECT_NEAR(p.principal_hz * 180 / M_PI, hz_tel_deg, 1e-12);
  EXPECT_NEAR(p.principal_v * 180 / M_PI, v_tel_deg, 1e-12);
}

}  // namespace

TEST(JobXmlRoundTrip, ImportThenProcessGivesTheSameDisplacements) {
  const fs::path dir = fs::temp_directory_path() / ("rgbdmon-jxl-" + std::to_string(getpid()));
  fs::remove_all(dir);
  const hal::sim::SimConfig cfg = rgbdmon_test::round_trip_config(hal::sim::CameraModel::PixelAngle);
  rgbdmon_test::simulate_round_trip(cfg, dir);
  if (HasFatalFailure()) return;
  for (int i = 0; i < 2; ++i) {
    const std::string e = i == 0 ? "epoch-00" : "epoch-01";
    auto meta = core::io::read_epoch_meta(dir / "sim" / e);
    ASSERT_TRUE(meta) << meta.message();
    const auto& p = std::get<core::geometry::PixelAngleCamera>(meta->camera.model()).params();
    bundle_to_job(dir / "sim" / e, dir / "jobs" / e, cfg, p.principal_hz * 180 / M_PI, p.principal_v * 180 / M_PI);
  }
  if (HasFatalFailure()) return;

  auto run = [&](const std::string& args) { return rgbdmon_test::run_binary(kBin, args, dir); };
  const auto imp = run("import " + (dir / "jobs").string() + " --out " + (dir / "imported").string());
  ASSERT_EQ(imp.code, 0) << imp.err;
  EXPECT_EQ(std::count(imp.out.begin(), imp.out.end(), '\n'), 2) << imp.out;
  for (const char* e : {"epoch-00", "epoch-01"}) {
    auto direct = core::io::read_epoch_meta(dir / "sim" / e);
    auto via = core::io::read_epoch_meta(dir / "imported" / e);
    ASSERT_TRUE(direct && via) << (via ? direct.message() : via.message());
    EXPECT_STREQ(via->camera.model_name(), "pixel-angle");
    EXPECT_NEAR((via->station - direct->station).norm(), 0, 1e-9);
    const auto& a = std::get<core::geometry::PixelAngleCamera>(direct->camera.model()).params();
    const auto& b = std::get<core::geometry::PixelAngleCamera>(via->camera.model()).params();
    EXPECT_NEAR(a.cx, b.cx, 1e-9);
    EXPECT_NEAR(a.cy, b.cy, 1e-9);
    EXPECT_NEAR(a.pixel_angle, b.pixel_angle, 1e-15);
    EXPECT_NEAR(a.principal_hz, b.principal_hz, 1e-13);
    EXPECT_NEAR(a.principal_v, b.principal_v, 1e-13);
    // The camera centre from S0/C0/Z0 and the image's angles against the simulator's own centre.
    EXPECT_NEAR((a.center - b.center).norm(), 0, 1e-6) << e << ": centre " << (a.center - b.center).transpose();
  }

  const auto a = run("process --no-pictures --reference " + (dir / "sim/epoch-00").string() + " --current " +
                     (dir / "sim/epoch-01").string() + " --out " + (dir / "direct").string());
  ASSERT_EQ(a.code, 0) << a.err;
  const auto b = run("process --no-pictures --reference " + (dir / "imported/epoch-00").string() + " --current " +
                     (dir / "imported/epoch-01").string() + " --out " + (dir / "via-jxl").string());
  ASSERT_EQ(b.code, 0) << b.err;
  const rgbdmon_test::CsvDifference d =
      rgbdmon_test::compare_displacements(dir / "direct" / "displacements.csv", dir / "via-jxl" / "displacements.csv");
  std::printf("JobXML round trip: %zu rows, largest displacement difference %.3g mm, pixel difference %.3g px\n",
              d.rows, d.mm, d.px);
  ASSERT_GT(d.rows, 100u);
  EXPECT_EQ(d.px, 0.0);  // the same image bytes: the same matches
  EXPECT_LE(d.mm, 1e-9);  // measured: 0 (the same station, so the same float offsets)
  fs::remove_all(dir);
}

TEST(JobXmlRoundTrip, MissingScanIsOneLine) {
  const fs::path dir = fs::temp_directory_path() / ("rgbdmon-jxl-err-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "job" / "Bridge Files");
  std::ofstream(dir / "job" / "Bridge.jxl")
      << "<?xml version=\"1.0\"?>\n<JOBFile jobName=\"B\" version=\"5.3\"><FieldBook>"
      << "<PointRecord ID=\"1\"><Name>S</Name><Grid><North>2</North><East>1</East><Elevation>3</Elevation></Grid></PointRecord>"
      << "<StationRecord ID=\"2\"><StationName>S</StationName></StationRecord>"
      << "<CameraRecord ID=\"3\"><CK>40</CK><PixelSizeX>0.004</PixelSizeX><PixelSizeY>0.004</PixelSizeY></CameraRecord>"
      << "<ImageRecord ID=\"4\"><StationID>2</StationID><CameraID>3</CameraID><FileName>Bridge Files\\i.png</FileName>"
      << "<HorizontalAngle>0</HorizontalAngle><VerticalAngle>90</VerticalAngle><Width>64</Width><Height>48</Height></ImageRecord>"
      << "<ScanningRecord ID=\"5\"><StationID>2</StationID><FileName>Bridge Files\\s.pts</FileName></ScanningRecord>"
      << "</FieldBook></JOBFile>\n";
  std::ofstream(dir / "job" / "Bridge Files" / "i.png") << "not read before the scan is found";
  const auto r = rgbdmon_test::run_binary(kBin, "import " + (dir / "job").string() + " --out " + (dir / "out").string(), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("ScanningRecord 5 file does not exist"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "job"));
  fs::remove_all(dir);
}
