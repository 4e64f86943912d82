#pragma once
// Runs a built binary (build/bin/rgbdmon) through the shell as outside suites do, its stdout
// and stderr caught in files under `dir`; and the displacements.csv reader the round trips share.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "hal/sim/simulator.hpp"
#include "tests/support/read_text.hpp"

namespace rgbdmon_test {

struct BinaryOutcome {
  int code = -1;  // exit status, or 128 + signal
  std::string out, err;
};

inline BinaryOutcome run_binary(const std::string& bin, const std::string& args, const std::filesystem::path& dir) {
  const std::filesystem::path o = dir / "stdout.txt", e = dir / "stderr.txt";
  const int st = std::system((bin + " " + args + " >" + o.string() + " 2>" + e.string()).c_str());
  BinaryOutcome r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  r.out = read_text(o);
  r.err = read_text(e);
  return r;
}

// A CSV with its header; every row split at every comma, so that an empty last field (the
// `flag` column of an unflagged row) is a field too: every row has the header's width.
inline std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& p, std::vector<std::string>& header) {
  std::istringstream f(read_text(p));
  std::string line;
  std::getline(f, line);
  header.clear();
  for (std::stringstream hs(line); std::getline(hs, line, ',');) header.push_back(line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(f, line)) {
    std::vector<std::string> r;
    size_t start = 0;
    for (size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1)
      r.push_back(line.substr(start, comma - start));
    r.push_back(line.substr(start));
    EXPECT_EQ(r.size(), header.size()) << p << ": " << line;
    rows.push_back(r);
  }
  return rows;
}

// The largest differences of two runs' displacements.csv: in the displacement columns (mm)
// and in the pixel columns (px). Fails when the headers or the row counts differ.
struct CsvDifference {
  size_t rows = 0;
  double mm = 0, px = 0;
};

inline CsvDifference compare_displacements(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::vector<std::string> ha, hb;
  const auto ra = read_csv(a, ha);
  const auto rb = read_csv(b, hb);
  CsvDifference d;
  EXPECT_EQ(ha, hb);
  EXPECT_EQ(ra.size(), rb.size());
  if (ha != hb || ra.size() != rb.size()) return d;
  d.rows = ra.size();
  for (size_t i = 0; i < ra.size(); ++i)
    for (size_t c = 0; c < ha.size() && c < ra[i].size() && c < rb[i].size(); ++c) {
      const std::string& h = ha[c];
      const double x = std::atof(ra[i][c].c_str()), y = std::atof(rb[i][c].c_str());
      if (h == "dx_mm" || h == "dy_mm" || h == "dh_mm" || h == "d3d_mm") d.mm = std::max(d.mm, std::abs(x - y));
      if (h == "ref_u" || h == "ref_v" || h == "cur_u" || h == "cur_v") d.px = std::max(d.px, std::abs(x - y));
    }
  return d;
}

// The import round trips' two epochs: a small beam (648 x 486 px, 40k scan points), unloaded
// then 7.96 mm, at national-grid coordinates (doubles matter), simulated into dir/sim.
inline hal::sim::SimConfig round_trip_config(hal::sim::CameraModel model) {
  hal::sim::SimConfig cfg;
  cfg.camera_model = model;
  cfg.width = 648;
  cfg.height = 486;
  cfg.pixel_angle_arcsec = 73.2;
  cfg.scan_points = 40000;
  cfg.loads_mm = {0, 7.96};
  cfg.origin = core::geometry::Vec3(512345.678, 5012345.678, 312.5);
  return cfg;
}

inline void simulate_round_trip(const hal::sim::SimConfig& cfg, const std::filesystem::path& dir) {
  ASSERT_TRUE(hal::sim::Simulator::validate(cfg));
  hal::sim::Simulator sim(cfg);
  std::vector<hal::sim::EpochReport> reports;
  ASSERT_TRUE(sim.run(dir / "sim", reports));
  ASSERT_EQ(reports.size(), 2u);
}

}  // namespace rgbdmon_test
