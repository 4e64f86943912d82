// The E57 round trip (issue 11): the simulator's epochs written as E57 (scan + pinhole image
// embedded, core/io/e57_writer) -> `rgbdmon import` -> `rgbdmon process` gives the same
// displacements as processing the simulator's bundles directly. The E57 writer stores the
// scan as single-precision offsets from the station, which is how the cloud reader holds
// any scan (float offsets from the station), so the two runs agree exactly. Also: import's one-line errors for exports it cannot read.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <unistd.h>

#include "core/io/e57_reader.hpp"
#include "core/io/e57_writer.hpp"
#include "core/io/epoch_bundle.hpp"
#include "core/io/point_cloud.hpp"
#include "hal/sim/simulator.hpp"
#include "tests/e2e/run_binary.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kBin = RGBDMON_BINARY_DIR "/bin/rgbdmon";  // import and process
const fs::path kE57 = fs::path(RGBDMON_SHARED_DIR) / "fixtures" / "e57";

using Outcome = rgbdmon_test::BinaryOutcome;

Outcome run(const fs::path& dir, const std::string& args) { return rgbdmon_test::run_binary(kBin, args, dir); }

// A bundle as an E57 file: the scan with its pose at the station, the image as pinhole.
void bundle_to_e57(const fs::path& bundle, const fs::path& e57) {
  auto meta = core::io::read_epoch_meta(bundle);
  ASSERT_TRUE(meta) << meta.message();
  const auto* cam = std::get_if<core::geometry::PinholeCamera>(&meta->camera.model());
  ASSERT_NE(cam, nullptr) << "the round trip needs the simulator's pinhole camera";
  const core::geometry::PinholeParams& p = cam->params();
  core::io::PointCloud cloud(1'000'000);
  cloud.origin = meta->station;  // float offsets from the station, as the appliance reads scans
  ASSERT_TRUE(core::io::read_point_cloud(meta->scan_file, cloud));
  core::io::E57Document doc;
  core::io::E57WriterScan scan;
  scan.name = "scan " + meta->epoch;
  scan.pose.translation = meta->station;
  for (size_t i = 0; i < cloud.points.size(); ++i) scan.points.push_back(cloud.world(i));
  doc.scans.push_back(std::move(scan));
  core::io::E57WriterImage im;
  im.name = "image " + meta->epoch;
  im.pose.rotation = Eigen::Quaterniond(Eigen::Matrix3d(p.rotation.transpose()));  // camera -> world
  im.pose.translation = p.center;
  im.width = p.width;
  im.height = p.height;
  im.pixel_width = 4.4e-6;
  im.focal_length = p.fx * im.pixel_width;
  im.pixel_height = im.focal_length / p.fy;
  im.principal_x = p.cx;
  im.principal_y = p.cy;
  std::ifstream f(meta->image_file, std::ios::binary);
  im.blob.assign(std::istreambuf_iterator<char>(f), {});
  im.png = meta->image_file.extension() == ".png";
  doc.images.push_back(std::move(im));
  auto st = core::io::write_e57(e57, doc);
  ASSERT_TRUE(st) << st.message();
}

}  // namespace

TEST(E57RoundTrip, ImportThenProcessGivesTheSameDisplacements) {
  const fs::path dir = fs::temp_directory_path() / ("rgbdmon-e57-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "e57");
  const hal::sim::SimConfig cfg = rgbdmon_test::round_trip_config(hal::sim::CameraModel::Pinhole);
  rgbdmon_test::simulate_round_trip(cfg, dir);
  if (HasFatalFailure()) return;
  for (const char* e : {"epoch-00", "epoch-01"}) bundle_to_e57(dir / "sim" / e, dir / "e57" / (std::string(e) + ".e57"));
  if (HasFatalFailure()) return;

  const Outcome imp = run(dir, "import " + (dir / "e57").string() + " --out " + (dir / "imported").string());
  ASSERT_EQ(imp.code, 0) << imp.err;
  EXPECT_EQ(std::count(imp.out.begin(), imp.out.end(), '\n'), 2) << imp.out;
  auto meta = core::io::read_epoch_meta(dir / "imported" / "epoch-01");
  ASSERT_TRUE(meta) << meta.message();
  EXPECT_STREQ(meta->camera.model_name(), "pinhole");
  EXPECT_NEAR((meta->station - cfg.origin).norm(), 0, 1e-9);

  const Outcome a = run(dir, "process --no-pictures --reference " + (dir / "sim/epoch-00").string() + " --current " +
                                 (dir / "sim/epoch-01").string() + " --out " + (dir / "direct").string());
  ASSERT_EQ(a.code, 0) << a.err;
  const Outcome b = run(dir, "process --no-pictures --reference " + (dir / "imported/epoch-00").string() +
                                 " --current " + (dir / "imported/epoch-01").string() + " --out " +
                                 (dir / "via-e57").string());
  ASSERT_EQ(b.code, 0) << b.err;
  const rgbdmon_test::CsvDifference d =
      rgbdmon_test::compare_displacements(dir / "direct" / "displacements.csv", dir / "via-e57" / "displacements.csv");
  ASSERT_GT(d.rows, 100u);
  const double worst_mm = d.mm, worst_px = d.px;
  std::printf("E57 round trip: %zu rows, largest displacement difference %.3g mm, pixel difference %.3g px\n",
              d.rows, worst_mm, worst_px);
  EXPECT_EQ(worst_px, 0.0);  // the same image bytes: the same matches
  // Both paths hold the scan as float(world - station): the E57's single-precision offsets
  // from the station are the very floats the cloud reader makes from the PLY (measured: 0).
  EXPECT_LE(worst_mm, 1e-9);
  fs::remove_all(dir);
}

TEST(E57RoundTrip, ImportErrorsAreOneLine) {
  if (!fs::exists(kE57)) GTEST_SKIP() << "no E57 fixtures at " << kE57 << " (shared/ absent)";
  const fs::path dir = fs::temp_directory_path() / ("rgbdmon-e57-err-" + std::to_string(getpid()));
  fs::create_directories(dir);
  for (const auto& [file, what] : std::vector<std::pair<std::string, std::string>>{
           {"bad-crc.e57", "bad CRC-32C"}, {"empty.e57", "no data3D scan"}, {"A4.e57", "no pinhole image"},
           {"PinholeImageWithDistortionParameters.e57", "no data3D scan"}}) {
    const Outcome r = run(dir, "import " + (kE57 / file).string() + " --out " + (dir / "out").string());
    EXPECT_EQ(r.code, 1) << file;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  }
  fs::remove_all(dir);
}
