// The rgbdmon binary as outside suites use it: the contract's outputs of process, fuse and
// match on a small simulated pair, and bad input: each gives one clear line on stderr and a
// non-zero exit, never a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <unistd.h>

#include "core/io/point_cloud.hpp"
#include "tests/support/read_text.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kBin = RGBDMON_BINARY_DIR "/bin/rgbdmon";
const std::string kSimBin = RGBDMON_BINARY_DIR "/bin/rgbdmon-sim";  // simulate, run --board sim

struct Outcome {
  int code = -1;
  std::string err, out;
};

fs::path g_dir;

Outcome run(const std::string& args, const std::string& bin = kBin) {
  const fs::path o = g_dir / "stdout.txt", e = g_dir / "stderr.txt";
  const std::string cmd = bin + " " + args + " >" + o.string() + " 2>" + e.string();
  const int st = std::system(cmd.c_str());
  Outcome r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  std::ifstream fe(e), fo(o);
  std::stringstream se, so;
  se << fe.rdbuf();
  so << fo.rdbuf();
  r.err = se.str();
  r.out = so.str();
  return r;
}

using rgbdmon_test::read_text;

void write_text(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

// A bad-input run: non-zero, not a crash (exit < 128), exactly one line that mentions `what`.
void expect_one_line_error(const Outcome& r, const std::string& what) {
  EXPECT_NE(r.code, 0);
  EXPECT_LT(r.code, 128) << "crashed: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << "expected '" << what << "' in: " << r.err;
}

fs::path copy_bundle(const char* name) {
  const fs::path d = g_dir / name;
  fs::remove_all(d);
  fs::copy(g_dir / "sim" / "epoch-01", d, fs::copy_options::recursive);
  return d;
}

class Cli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    g_dir = fs::temp_directory_path() / ("rgbdmon-cli-" + std::to_string(getpid()));
    fs::remove_all(g_dir);
    fs::create_directories(g_dir);
    const Outcome r = run("simulate --out " + (g_dir / "sim").string() +
                      " --width 648 --height 486 --pixel-angle-arcsec 73.2 --scan-points 40000 --loads 0,7.96",
                          kSimBin);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(g_dir); }
  std::string ref() const { return (g_dir / "sim" / "epoch-00").string(); }
  std::string cur() const { return (g_dir / "sim" / "epoch-01").string(); }
};

}  // namespace

TEST_F(Cli, HelpForEveryCommand) {
  for (const char* c : {"--help", "process --help", "fuse --help", "match --help"}) {
    const Outcome r = run(c);
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find("usage"), std::string::npos) << c;
  }
  for (const char* c : {"--help", "simulate --help", "run --help", "process --help"}) {
    const Outcome r = run(c, kSimBin);
    EXPECT_EQ(r.code, 0) << "rgbdmon-sim " << c;
    EXPECT_NE(r.out.find("usage"), std::string::npos) << "rgbdmon-sim " << c;
  }
  expect_one_line_error(run("frobnicate"), "unknown command");
}

TEST_F(Cli, ProcessWritesTheContractOutputs) {
  const fs::path out = g_dir / "out-process";
  const Outcome r = run("process --reference " + ref() + " --current " + cur() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream csv(out / "displacements.csv");
  std::string header;
  std::getline(csv, header);
  for (const char* col : {"id", "ref_u", "ref_v", "cur_u", "cur_v", "ref_x", "ref_y", "ref_h", "cur_x", "cur_y",
                          "cur_h", "dx_mm", "dy_mm", "dh_mm", "d3d_mm", "sigma_dh_mm"}) {
    std::stringstream hs(header);
    bool found = false;
    for (std::string c; std::getline(hs, c, ',');) found = found || c == col;
    EXPECT_TRUE(found) << col << " missing in " << header;
  }
  int rows = 0, flagged = 0;
  double dh_sum = 0;
  for (std::string line; std::getline(csv, line); ++rows) {
    std::vector<std::string> f;
    // the flag is the last column: a row ends in "," when it has none
    flagged += !line.empty() && line.back() != ',';
    for (std::stringstream ls(line); std::getline(ls, line, ',');) f.push_back(line);
    dh_sum += std::atof(f[13].c_str());
  }
  EXPECT_GT(rows, 200);
  // the beam sags: the mean dh over the image is negative (the wall and supports stay put)
  EXPECT_LT(dh_sum / rows, -0.5);
  const std::string summary = read_text(out / "summary.json");
  for (const char* key : {"\"matches\"", "\"candidates\"", "\"detector\": \"orb\"", "\"seconds\""})
    EXPECT_NE(summary.find(key), std::string::npos) << key;
  // "flagged" counts the rows whose `flag` column says why their error model is weak
  EXPECT_NE(summary.find("\"flagged\": " + std::to_string(flagged) + ","), std::string::npos)
      << flagged << " flagged rows in displacements.csv; " << summary;
  EXPECT_TRUE(fs::exists(out / "vectors.png"));
  EXPECT_TRUE(fs::exists(out / "dh_histogram.png"));
}

TEST_F(Cli, ProcessWithEveryDetector) {
  for (const char* d : {"akaze", "brisk", "sift", "kaze"}) {
    const fs::path out = g_dir / (std::string("out-") + d);
    const Outcome r = run("process --reference " + ref() + " --current " + cur() + " --out " + out.string() +
                      " --no-pictures --detector " + d + " --max-disp-mm 20 --threads 2");
    EXPECT_EQ(r.code, 0) << d << ": " << r.err;
    EXPECT_NE(read_text(out / "summary.json").find(std::string("\"detector\": \"") + d + "\""), std::string::npos);
  }
  expect_one_line_error(run("process --reference " + ref() + " --current " + cur() + " --out " +
                            (g_dir / "x").string() + " --detector surf"),
                        "non-free");
}

TEST_F(Cli, ProcessWithGrownSubsets) {
  const fs::path out = g_dir / "out-grow";
  const Outcome r = run("process --reference " + ref() + " --current " + cur() + " --out " + out.string() +
                        " --no-pictures --grow-subsets");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream csv(out / "displacements.csv");
  int rows = -1;  // the header
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_GT(rows, 200);
}

TEST_F(Cli, FuseWritesDepthTiffAndRoi) {
  const fs::path out = g_dir / "out-fuse";
  const Outcome r = run("fuse " + ref() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const cv::Mat d = cv::imread((out / "depth.tiff").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(d.type(), CV_32F);
  EXPECT_EQ(d.cols, 648);
  EXPECT_EQ(d.rows, 486);
  const cv::Mat roi = cv::imread((out / "roi.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(roi.type(), CV_8U);
  // centre pixel: the beam, about 5 m away
  EXPECT_NEAR(d.at<float>(243, 324), 5.0, 0.1);
  EXPECT_EQ(roi.at<uint8_t>(243, 324), 255);
  int nan_outside = 0, outside = 0;
  for (int v = 0; v < d.rows; ++v)
    for (int u = 0; u < d.cols; ++u)
      if (!roi.at<uint8_t>(v, u)) {
        ++outside;
        nan_outside += std::isnan(d.at<float>(v, u));
      }
  EXPECT_EQ(nan_outside, outside);
  EXPECT_TRUE(fs::exists(out / "depth.png"));
}

TEST_F(Cli, MatchWritesMatches) {
  const fs::path out = g_dir / "out-match";
  const Outcome r = run("match " + ref() + "/image.jpg " + cur() + "/image.jpg --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream csv(out / "matches.csv");
  std::string header;
  std::getline(csv, header);
  for (const char* col : {"ref_u", "ref_v", "cur_u", "cur_v"}) EXPECT_NE(header.find(col), std::string::npos);
  EXPECT_NE(read_text(out / "summary.json").find("\"matches\""), std::string::npos);
}

TEST_F(Cli, BadInputGivesOneClearLine) {
  const std::string out = " --out " + (g_dir / "out-bad").string();
  expect_one_line_error(run("process --reference " + ref() + " --current " + cur() + out + " --bogus 1"),
                        "unknown option --bogus");
  expect_one_line_error(run("process --reference " + ref() + out), "--current");
  expect_one_line_error(run("process --reference /nonexistent --current " + cur() + out), "/nonexistent");

  // a missing key names the key and the file
  const fs::path nokey = copy_bundle("nokey");
  std::string j = read_text(nokey / "epoch.json");
  const auto at = j.find("\"pixel_angle_arcsec\"");
  ASSERT_NE(at, std::string::npos);
  j.replace(at, std::string("\"pixel_angle_arcsec\"").size(), "\"pixel_angle_zzz\"");
  write_text(nokey / "epoch.json", j);
  expect_one_line_error(run("process --reference " + ref() + " --current " + nokey.string() + out),
                        "pixel_angle_arcsec");

  // an image that does not decode
  const fs::path badimg = copy_bundle("badimg");
  write_text(badimg / "image.jpg", "this is not a JPEG");
  expect_one_line_error(run("process --reference " + ref() + " --current " + badimg.string() + out),
                        "does not decode");

  // a scan that does not cover the image (all points behind the camera)
  const fs::path noscan = copy_bundle("noscan");
  core::io::PointCloud c(100);
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(c.points.try_push(Eigen::Vector3f(0.01f * i, -20.0f, 0.0f)));
  ASSERT_TRUE(core::io::write_ply(noscan / "scan.ply", c).ok());
  const Outcome r = run("process --reference " + ref() + " --current " + noscan.string() + out);
  expect_one_line_error(r, "scan");
  expect_one_line_error(run("fuse " + noscan.string() + out), "cover");

  // a truncated scan
  const fs::path trunc = copy_bundle("trunc");
  fs::resize_file(trunc / "scan.ply", fs::file_size(trunc / "scan.ply") / 2);
  expect_one_line_error(run("process --reference " + ref() + " --current " + trunc.string() + out), "scan.ply");

  // zero matches: a featureless current image
  const fs::path blank = copy_bundle("blank");
  cv::imwrite((blank / "image.jpg").string(), cv::Mat(486, 648, CV_8U, cv::Scalar(128)));
  const Outcome z = run("process --reference " + ref() + " --current " + blank.string() + out);
  EXPECT_NE(z.code, 0);
  EXPECT_LT(z.code, 128);
  EXPECT_EQ(std::count(z.err.begin(), z.err.end(), '\n'), 1) << z.err;

  // match: unreadable image
  expect_one_line_error(run("match /nonexistent.png " + cur() + "/image.jpg" + out), "/nonexistent.png");
}
