// The sub-pixel error budget on the harder wood simulator (issue 12 item 4), part of
// e2e_precision_test (not under qemu). HarderWoodGrownSubsets guards the figures of
// docs/matching.md; DISABLED_HarderWoodPair is the experiment, run by hand (~15 s a variant):
//   build/tests/e2e_precision_test --gtest_filter='SubpixelBudget.*' --gtest_also_run_disabled_tests
//   RGBDMON_BUDGET=wood,nojpeg,... selects the simulator variants (default: all),
//   RGBDMON_BUDGET_RADII=10,15,20 the subset radii, RGBDMON_BUDGET_GROW=1 the subset growth
// For each variant it renders the harder wood pair (reference + 7.96 mm load, no pole),
// matches the two images with ImageMatcher and scores every match on the beam interior
// against the simulator's truth: the median 2D error, the median 2D sigma the refiner
// reports, the mean signed error per tenth of the fractional displacement (interpolation
// bias), and the truth's own round trip (reference pixel -> world -> reference pixel).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/summary_stats.hpp"
#include "core/matching/image_matcher.hpp"
#include "hal/sim/simulator.hpp"
#include "tests/core/pipeline/loaded_epoch.hpp"
#include "tests/e2e/harder_sim.hpp"

namespace fs = std::filesystem;

namespace {

double median(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  std::vector<double> scratch(v.size());
  return core::analysis::summarize(v, scratch).median;
}

// The harder wood pair without the pole (tests/e2e/harder_sim.hpp): reference + 7.96 mm.
hal::sim::SimConfig harder() {
  hal::sim::SimConfig sc = rgbdmon_test::harder();
  sc.occluder_epoch = -1;
  sc.loads_mm = {0, 7.960};
  sc.scan_points = 20000;  // the images only
  return sc;
}

struct Variant {
  const char* name;
  void (*apply)(hal::sim::SimConfig&);
};

const Variant kVariants[] = {
    {"wood", [](hal::sim::SimConfig&) {}},
    {"nojpeg", [](hal::sim::SimConfig& c) { c.jpeg = false; }},
    {"noblur", [](hal::sim::SimConfig& c) { c.blur = false; }},
    {"noshadow", [](hal::sim::SimConfig& c) { c.shadow = false; }},
    {"nocalib", [](hal::sim::SimConfig& c) { c.calib_dcx_px = c.calib_dcy_px = c.calib_radial_px = 0; }},
    {"nopointing", [](hal::sim::SimConfig& c) { c.pointing_deg = 0; }},
    {"nonoise", [](hal::sim::SimConfig& c) { c.sensor_noise = false; }},
    {"noillum", [](hal::sim::SimConfig& c) { c.illumination = false; }},
    {"clean", [](hal::sim::SimConfig& c) {
       c.jpeg = false;
       c.sensor_noise = false;
       c.shadow = false;
       c.illumination = false;
     }},
    {"speckle", [](hal::sim::SimConfig& c) {
       c.beam_texture = hal::sim::BeamTexture::Speckle;
       c.shadow = false;
       c.pointing_deg = 0;
       c.calib_dcx_px = c.calib_dcy_px = c.calib_radial_px = 0;
     }},
};

bool selected(const char* name) {
  const char* env = std::getenv("RGBDMON_BUDGET");
  if (!env) return true;
  const std::string list = std::string(",") + env + ",";
  return list.find(std::string(",") + name + ",") != std::string::npos;
}

void score(const char* variant, const char* method, const hal::sim::SceneTruth& truth,
           const rgbdmon_test::LoadedEpoch& ref, const rgbdmon_test::LoadedEpoch& cur,
           const core::matching::MatcherConfig& mc, double* median_err = nullptr, size_t* interior = nullptr) {
  core::matching::ImageMatcher m(mc, ref.grey.cols, ref.grey.rows);
  ASSERT_TRUE(m.prepare_reference(ref.grey, cv::Mat()).ok());
  core::BoundedVector<core::matching::Match> out(size_t(mc.max_features));
  core::matching::MatchStats stats;
  auto st = m.match(cur.grey, cv::Mat(), out, stats);
  ASSERT_TRUE(st.ok()) << st.message();
  std::vector<double> err, sig, eu, ev, trip;
  double bias_u[10] = {}, bias_v[10] = {};
  int radii[4] = {};  // interior matches per subset radius level (r, 3r/2, 2r)
  int count_u[10] = {}, count_v[10] = {};
  for (const auto& x : out) {
    const auto t = truth.at(ref.meta.camera, {x.ref_u, x.ref_v}, 0, 1, 0.005);
    if (!t.hit || t.region != hal::sim::Region::Interior) continue;
    core::geometry::Pixel c{NAN, NAN}, r{NAN, NAN};
    if (!truth.project(cur.meta.camera, t.ref_world + t.displacement, c)) continue;
    if (truth.project(ref.meta.camera, t.ref_world, r)) trip.push_back(std::hypot(r.u - x.ref_u, r.v - x.ref_v));
    const double du = x.cur_u - c.u, dv = x.cur_v - c.v;
    err.push_back(std::hypot(du, dv));
    const int rad = m.reference_radius(x.id);
    ++radii[rad == mc.subset_radius ? 0 : rad == 2 * mc.subset_radius ? 2 : rad == 3 * mc.subset_radius ? 3 : 1];
    sig.push_back(std::hypot(x.sigma_u, x.sigma_v));
    eu.push_back(du);
    ev.push_back(dv);
    const double fu = c.u - x.ref_u - std::floor(c.u - x.ref_u), fv = c.v - x.ref_v - std::floor(c.v - x.ref_v);
    bias_u[std::min(9, int(fu * 10))] += du, ++count_u[std::min(9, int(fu * 10))];
    bias_v[std::min(9, int(fv * 10))] += dv, ++count_v[std::min(9, int(fv * 10))];
  }
  long work[2] = {};  // sum of subset areas over all matches: at the base radius, as chosen
  for (const auto& x : out) {
    const long side = 2 * m.reference_radius(x.id) + 1, base = 2 * mc.subset_radius + 1;
    work[0] += base * base;
    work[1] += side * side;
  }
  std::printf("[ budget ] %-10s %-14s subset area of all %zu matches: %.2f x the base\n", variant, method, out.size(),
              double(work[1]) / double(work[0]));
  std::vector<double> scratch(eu.size());
  const core::analysis::SummaryStats u = core::analysis::summarize(eu, scratch), v = core::analysis::summarize(ev, scratch);
  const double mu = u.mean, su = u.sd, mv = v.mean, sv = v.sd;
  std::printf("[ budget ] %-10s %-14s interior %5zu of %5zu: median |err| %.4f px, median sigma %.4f px; "
              "u mean %+.4f sd %.4f, v mean %+.4f sd %.4f; truth round trip max %.5f px; radii r/1.5r/2r/3r %d/%d/%d/%d\n",
              variant, method, err.size(), out.size(), median(err), median(sig), mu, su, mv, sv,
              trip.empty() ? NAN : *std::max_element(trip.begin(), trip.end()), radii[0], radii[1], radii[2], radii[3]);
  if (median_err) *median_err = median(err);
  if (interior) *interior = err.size();
  std::printf("[ budget ] %-10s %-14s bias u by frac:", variant, method);
  for (int k = 0; k < 10; ++k) std::printf(" %+.3f", count_u[k] ? bias_u[k] / count_u[k] : NAN);
  std::printf("\n[ budget ] %-10s %-14s bias v by frac:", variant, method);
  for (int k = 0; k < 10; ++k) std::printf(" %+.3f", count_v[k] ? bias_v[k] / count_v[k] : NAN);
  std::printf("\n");
}

// The harder pair of `sc` rendered into a scratch folder and read back (the folder is removed
// by the destructor).
struct RenderedPair {
  fs::path dir;
  std::optional<hal::sim::SceneTruth> truth;
  rgbdmon_test::LoadedEpoch ref{100000}, cur{100000};
  ~RenderedPair() {
    if (!dir.empty()) fs::remove_all(dir);
  }
};

void render_pair(const hal::sim::SimConfig& sc, const std::string& name, RenderedPair& out) {
  ASSERT_TRUE(hal::sim::Simulator::validate(sc).ok());
  out.dir = fs::temp_directory_path() / ("rgbdmon-budget-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(out.dir);
  hal::sim::Simulator sim(sc);
  std::vector<hal::sim::EpochReport> reports;
  ASSERT_TRUE(sim.run(out.dir, reports).ok());
  out.truth.emplace(sim.scene_truth());
  ASSERT_NO_FATAL_FAILURE(rgbdmon_test::load_epoch(out.dir / "epoch-00", out.ref));
  ASSERT_NO_FATAL_FAILURE(rgbdmon_test::load_epoch(out.dir / "epoch-01", out.cur));
}

}  // namespace

TEST(SubpixelBudget, DISABLED_HarderWoodPair) {
  for (const Variant& v : kVariants) {
    if (!selected(v.name)) continue;
    hal::sim::SimConfig sc = harder();
    v.apply(sc);
    RenderedPair pair;
    ASSERT_NO_FATAL_FAILURE(render_pair(sc, v.name, pair));
    core::matching::MatcherConfig mc;
    mc.threads = 2;
    const char* radii = std::getenv("RGBDMON_BUDGET_RADII");
    for (const char* p = radii ? radii : "10"; *p;) {
      char* end = nullptr;
      mc.subset_radius = int(std::strtol(p, &end, 10));
      if (end == p) break;
      char method[32];
      mc.grow_subsets = std::getenv("RGBDMON_BUDGET_GROW") != nullptr;
      std::snprintf(method, sizeof method, "r%d%s", mc.subset_radius, mc.grow_subsets ? " grown" : "");
      ASSERT_NO_FATAL_FAILURE(score(v.name, method, *pair.truth, pair.ref, pair.cur, mc));
      p = *end ? end + 1 : end;
    }
  }
}

TEST(SubpixelBudget, HarderWoodGrownSubsets) {
  // measured: 0.0489 px median with 21 x 21 subsets, 0.0234 px grown (docs/matching.md)
  RenderedPair pair;
  ASSERT_NO_FATAL_FAILURE(render_pair(harder(), "grown", pair));
  core::matching::MatcherConfig mc;
  mc.threads = 2;
  double fixed = NAN, grown = NAN;
  size_t n_fixed = 0, n_grown = 0;
  ASSERT_NO_FATAL_FAILURE(score("wood", "r10", *pair.truth, pair.ref, pair.cur, mc, &fixed, &n_fixed));
  mc.grow_subsets = true;
  ASSERT_NO_FATAL_FAILURE(score("wood", "r10 grown", *pair.truth, pair.ref, pair.cur, mc, &grown, &n_grown));
  EXPECT_LT(fixed, 0.058);
  EXPECT_LT(grown, 0.028);
  EXPECT_GE(n_grown, 1300u);
}
