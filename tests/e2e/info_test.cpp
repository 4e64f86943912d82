// `rgbdmon info FILE...` as outside suites run it (contract, "rgbdmon info FILE"): the JSON
// fields for the LAS, PTX and PTS fixtures, the JobXML fixture and a small simulated epoch
// bundle; several files; bad input gives one line on stderr and a non-zero exit, never a crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "core/io/json.hpp"
#include "hal/sim/simulator.hpp"
#include "tests/support/read_text.hpp"

namespace fs = std::filesystem;
using core::io::JsonValue;

namespace {

const std::string kBin = RGBDMON_BINARY_DIR "/bin/rgbdmon";  // info is in the product binary
const fs::path kFixtures = fs::path(RGBDMON_SHARED_DIR) / "fixtures";

#define REQUIRE_FIXTURES(dir) \
  if (!fs::is_directory(kFixtures / dir)) GTEST_SKIP() << "fixtures not found: " << kFixtures / dir

fs::path g_dir;

struct Outcome {
  int code = -1;
  std::string out, err;
  std::vector<std::string> lines;  // stdout's lines
};

Outcome info(const std::string& args) {
  const fs::path o = g_dir / "stdout.txt", e = g_dir / "stderr.txt";
  const std::string cmd = kBin + " info " + args + " >" + o.string() + " 2>" + e.string();
  const int st = std::system(cmd.c_str());
  Outcome r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  r.out = rgbdmon_test::read_text(o);
  r.err = rgbdmon_test::read_text(e);
  std::istringstream s(r.out);
  for (std::string line; std::getline(s, line);) r.lines.push_back(line);
  return r;
}

JsonValue parse(const std::string& text) {
  auto v = core::io::JsonParser().parse(text, "stdout");
  EXPECT_TRUE(v.ok()) << v.message() << "\n" << text;
  return v ? *v : JsonValue();
}

// The one object of a single-file run.
JsonValue info_object(const fs::path& file) {
  const Outcome r = info(file.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.lines.size(), 1u) << r.out;
  return parse(r.out);
}

std::string str(const JsonValue& o, const char* key) {
  const JsonValue* v = o.find(key);
  return v && v->is_string() ? v->as_string() : "<" + std::string(key) + " absent>";
}
double num(const JsonValue& o, const char* key) {
  const JsonValue* v = o.find(key);
  return v && v->is_number() ? v->as_number() : -1;
}
std::vector<double> xyz(const JsonValue* v) {
  std::vector<double> r;
  if (v && v->is_array())
    for (size_t i = 0; i < v->size(); ++i) r.push_back((*v)[i].is_number() ? (*v)[i].as_number() : -1);
  return r;
}

void expect_one_line_error(const Outcome& r, const std::string& what) {
  EXPECT_NE(r.code, 0);
  EXPECT_LT(r.code, 128) << "crashed: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << "expected '" << what << "' in: " << r.err;
}

class Info : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    g_dir = fs::temp_directory_path() / ("rgbdmon-info-" + std::to_string(getpid()));
    fs::remove_all(g_dir);
    fs::create_directories(g_dir);
    hal::sim::SimConfig c;  // a small bundle, made through the simulator library
    c.width = 320;
    c.height = 240;
    c.pixel_angle_arcsec = 120;
    c.supersample = 1;
    c.scan_points = 4000;
    c.loads_mm = {0};
    c.origin = core::geometry::Vec3(512345.678, 5012345.678, 210.0);
    ASSERT_TRUE(hal::sim::Simulator::validate(c).ok());
    hal::sim::Simulator sim(c);
    auto rep = sim.write_epoch(0, g_dir / "epoch-00");
    ASSERT_TRUE(rep.ok()) << rep.message();
    g_scan_points = sim.cloud().points.size();
  }
  static void TearDownTestSuite() { fs::remove_all(g_dir); }
  static inline size_t g_scan_points = 0;
};

}  // namespace

TEST_F(Info, LasFixtures) {
  REQUIRE_FIXTURES("las");
  struct Las {
    const char* name;
    const char* version;
    int format;
    double points;
    std::vector<double> first;  // integer * scale + offset in double, as stored
  };
  const Las cases[] = {
      {"permutations-1.0_0.las", "1.0", 0, 1, {470692.44, 4602888.9, 16.0}},
      {"permutations-1.1_1.las", "1.1", 1, 1, {470692.44, 4602888.9, 16.0}},
      {"permutations-1.2_2.las", "1.2", 2, 1, {470692.44, 4602888.9, 16.0}},
      {"permutations-1.2_3.las", "1.2", 3, 1, {470692.44, 4602888.9, 16.0}},
      {"100-points.las", "1.2", 3, 100, {636782.3200000001, 849043.18, 426.41}},
      {"1.2-with-color.las", "1.2", 3, 1065, {637012.24, 849028.31, 431.66}},
      {"extrabytes.las", "1.4", 3, 1065, {637012.24, 849028.31, 431.66}},
      {"test1_4.las", "1.4", 6, 1000, {1694510.3869346841, 1816497.966263977, 5598.3596128149675}},
  };
  for (const Las& c : cases) {
    SCOPED_TRACE(c.name);
    const JsonValue o = info_object(kFixtures / "las" / c.name);
    EXPECT_EQ(str(o, "kind"), "point-cloud");
    EXPECT_EQ(str(o, "format"), "las");
    EXPECT_EQ(str(o, "version"), c.version);
    EXPECT_EQ(num(o, "point_format"), c.format);
    EXPECT_EQ(num(o, "points"), c.points);
    EXPECT_EQ(xyz(o.find("first")), c.first);  // exactly: printed shortest, read back
    const JsonValue* b = o.find("bounds");
    ASSERT_TRUE(b && b->is_object());
    const auto lo = xyz(b->find("min")), hi = xyz(b->find("max"));
    ASSERT_EQ(lo.size(), 3u);
    ASSERT_EQ(hi.size(), 3u);
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(lo[a], c.first[a]);
      EXPECT_GE(hi[a], c.first[a]);
    }
  }
  const JsonValue empty = info_object(kFixtures / "las" / "no-points.las");
  EXPECT_EQ(num(empty, "points"), 0);
  EXPECT_TRUE(empty.find("first") && empty.find("first")->is_null());
  // The header's bounds of 1.2-with-color.las, which match its points.
  const JsonValue color = info_object(kFixtures / "las" / "1.2-with-color.las");
  EXPECT_EQ(xyz(color.find("bounds")->find("min")),
            (std::vector<double>{635619.85, 848899.7000000001, 406.59000000000003}));
  EXPECT_EQ(xyz(color.find("bounds")->find("max")), (std::vector<double>{638982.55, 853535.43, 586.38}));
}

TEST_F(Info, PtxAndPts) {
  REQUIRE_FIXTURES("pointclouds");
  const JsonValue ptx = info_object(kFixtures / "pointclouds" / "1.2-with-color.ptx");
  EXPECT_EQ(str(ptx, "kind"), "point-cloud");
  EXPECT_EQ(str(ptx, "format"), "ptx");
  EXPECT_EQ(ptx.find("version"), nullptr);
  EXPECT_GT(num(ptx, "points"), 0);
  EXPECT_LE(num(ptx, "points"), 15 * 71);
  const auto first = xyz(ptx.find("first"));
  ASSERT_EQ(first.size(), 3u);
  EXPECT_NEAR(first[0], 637012.24, 0.005);
  EXPECT_NEAR(first[1], 849028.31, 0.005);
  EXPECT_NEAR(first[2], 431.66, 0.005);
  for (const auto& [name, points] : {std::pair{"test.pts", 19}, {"site_56_8.pts", 8}}) {
    const JsonValue pts = info_object(kFixtures / "pointclouds" / name);
    EXPECT_EQ(str(pts, "format"), "pts") << name;
    EXPECT_EQ(num(pts, "points"), points) << name;
    EXPECT_EQ(xyz(pts.find("first")).size(), 3u) << name;
  }
}

TEST_F(Info, JobXml) {
  REQUIRE_FIXTURES("jobxml");
  const JsonValue o = info_object(kFixtures / "jobxml" / "trimble_jxl_sample.jxl");
  EXPECT_EQ(str(o, "kind"), "jobxml");
  const JsonValue* st = o.find("stations");
  ASSERT_TRUE(st && st->is_array());
  ASSERT_EQ(st->size(), 1u);
  EXPECT_EQ(str((*st)[0], "name"), "200");
  ASSERT_TRUE(o.find("images") && o.find("images")->is_array());
  ASSERT_TRUE(o.find("scans") && o.find("scans")->is_array());
}

TEST_F(Info, EpochBundle) {
  const JsonValue o = info_object(g_dir / "epoch-00");
  EXPECT_EQ(str(o, "kind"), "epoch-bundle");
  EXPECT_EQ(str(o, "epoch"), "00");
  const JsonValue* cam = o.find("camera");
  ASSERT_TRUE(cam && cam->is_object());
  EXPECT_EQ(str(*cam, "model"), "pixel-angle");
  EXPECT_EQ(num(*cam, "width"), 320);
  EXPECT_EQ(num(*cam, "height"), 240);
  ASSERT_TRUE(o.find("image") && o.find("scan"));
  EXPECT_EQ(str(*o.find("image"), "file"), "image.jpg");
  EXPECT_EQ(str(*o.find("scan"), "file"), "scan.ply");
  EXPECT_EQ(num(*o.find("scan"), "points"), static_cast<double>(g_scan_points));
  EXPECT_GT(g_scan_points, 1000u);
}

TEST_F(Info, SeveralFilesOneObjectPerLine) {
  const fs::path bundle = g_dir / "epoch-00", scan = bundle / "scan.ply";
  Outcome r = info(bundle.string() + " " + scan.string());
  EXPECT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(r.lines.size(), 2u) << r.out;
  EXPECT_EQ(str(parse(r.lines[0]), "file"), bundle.string());
  EXPECT_EQ(str(parse(r.lines[1]), "kind"), "point-cloud");
  EXPECT_EQ(num(parse(r.lines[1]), "points"), static_cast<double>(g_scan_points));
  // A bad file in the middle: its line on stderr, the others still described, exit 1.
  r = info(scan.string() + " " + (g_dir / "absent.las").string() + " " + scan.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.lines.size(), 2u) << r.out;
  expect_one_line_error(r, "absent.las: no such file");
}

TEST_F(Info, BadInputIsOneLine) {
  expect_one_line_error(info(""), "missing FILE");
  expect_one_line_error(info((g_dir / "absent.ply").string()), "absent.ply");
  std::ofstream(g_dir / "notes.doc") << "x";
  expect_one_line_error(info((g_dir / "notes.doc").string()), "notes.doc: not a kind");
  std::ofstream(g_dir / "scan.laz") << "LASF";
  expect_one_line_error(info((g_dir / "scan.laz").string()), "las2las");
  fs::create_directories(g_dir / "not-a-bundle");
  expect_one_line_error(info((g_dir / "not-a-bundle").string()), "epoch.json");
  if (!fs::is_directory(kFixtures / "las")) GTEST_SKIP() << "fixtures not found: " << kFixtures / "las";
  expect_one_line_error(info((kFixtures / "las" / "garbage_nVariableLength.las").string()),
                        "garbage_nVariableLength.las: byte 100:");
  expect_one_line_error(info((kFixtures / "las" / "bad_vlr_count.las").string()),
                        "bad_vlr_count.las: byte 429:");
  // Truncated copies of a LAS and a PTX fixture.
  for (const char* rel : {"las/test1_4.las", "pointclouds/1.2-with-color.ptx"}) {
    const std::string all = rgbdmon_test::read_text(kFixtures / rel);
    for (size_t len : {all.size() / 3, all.size() - 7}) {
      const fs::path cut = g_dir / ("cut-" + std::to_string(len) + fs::path(rel).extension().string());
      std::ofstream(cut, std::ios::binary) << all.substr(0, len);
      expect_one_line_error(info(cut.string()), cut.filename().string());
    }
  }
}
