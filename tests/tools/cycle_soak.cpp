// cycle_soak [--epochs N] [--board FILE] [--config FILE] [--data DIR] [--width W --height H]
//            [--scan-points N] [--loads LIST]
// The soak benchmark of the appliance's epoch cycle (scripts/soak runs it; not a ctest):
// the sim board (board/sim/board.conf + rgbdmon.conf by default: 2592 x 1944 images,
// 3/4 of 400,000 scan points, the simulated beam cycling through its load steps with
// alarms and re-measurements, reports written, the raw ring evicting), slept on the
// SimClock, so N hourly epochs run in N times the processing time. Prints the resident set
// (VmRSS of /proc/self/status) and the live heap at epochs 2, 50, 100, 150 and 200 (and at
// every multiple of 50, and the last), with each epoch's heap allocations by source
// (tests/bench/alloc_counter: own, OpenCV internal, C libraries, simulated devices).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "firmware/console/config_editor.hpp"
#include "firmware/cycle/epoch_cycle.hpp"
#include "firmware/config/board_mapping.hpp"
#include "board/sim/sim_board.hpp"
#include "tests/bench/alloc_counter.hpp"

namespace fs = std::filesystem;
using namespace firmware;
using bench::AllocSource;

namespace {

long rss_kb() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return -1;
  char line[256];
  long kb = -1;
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, "VmRSS:", 6) == 0) kb = std::atol(line + 6);
  std::fclose(f);
  return kb;
}

int usage() {
  std::fprintf(stderr,
               "usage: cycle_soak [--epochs N] [--board FILE] [--config FILE] [--data DIR] [--width W --height H]\n"
               "                  [--scan-points N] [--loads LIST]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  long epochs = 200, width = 0, height = 0, scan_points = 0;
  fs::path board_file = RGBDMON_SOURCE_DIR "/board/sim/board.conf", site = RGBDMON_SOURCE_DIR "/board/sim/rgbdmon.conf";
  fs::path data;
  board::sim::SimBoardOptions opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage();
    const char* v = argv[++i];
    if (a == "--epochs") epochs = std::atol(v);
    else if (a == "--board") board_file = v;
    else if (a == "--config") site = v;
    else if (a == "--data") data = v;
    else if (a == "--width") width = std::atol(v);
    else if (a == "--height") height = std::atol(v);
    else if (a == "--scan-points") scan_points = std::atol(v);
    else if (a == "--loads") {
      opt.loads_mm.clear();
      for (char* p = const_cast<char*>(v); *p;) {
        char* end = nullptr;
        opt.loads_mm.push_back(std::strtod(p, &end));
        if (end == p) return usage();
        p = *end == ',' ? end + 1 : end;
      }
    } else return usage();
  }
  if (epochs < 2) return usage();

  console::ConfigEditor editor;
  if (auto st = editor.load(board_file, site); !st) return std::fprintf(stderr, "cycle_soak: %s\n", st.message().c_str()), 1;
  firmware::config::Config cfg = editor.config();
  if (width > 0 && height > 0) {
    cfg.capacities.image_width = width;
    cfg.capacities.image_height = height;
  }
  opt.scan_points = scan_points;
  bool temp = false;
  if (data.empty()) {
    char tmpl[] = "/tmp/rgbdmon-soak-XXXXXX";
    if (!::mkdtemp(tmpl)) return std::fprintf(stderr, "cycle_soak: cannot create a temporary directory\n"), 1;
    data = tmpl;
    temp = true;
  }
  fs::create_directories(data);
  storage::Storage db;
  if (auto st = db.open(data / storage::Storage::kFileName); !st) return std::fprintf(stderr, "cycle_soak: %s\n", st.message().c_str()), 1;
  storage::RawRing ring;
  if (auto st = ring.open(data / "raw", std::uint64_t(cfg.raw_quota_mb) << 20, size_t(cfg.raw_quota_mb) + 16); !st)
    return std::fprintf(stderr, "cycle_soak: %s\n", st.message().c_str()), 1;
  board::sim::SimBoard board(firmware::config::board_settings(cfg), data, opt);
  if (auto st = board.start(); !st) return std::fprintf(stderr, "cycle_soak: %s\n", st.message().c_str()), 1;
  cycle::EpochCycle cyc(cfg, board.devices(), db, ring, data);
  if (auto st = cyc.start(); !st) return std::fprintf(stderr, "cycle_soak: %s\n", st.message().c_str()), 1;

  std::printf("cycle_soak: %ld epochs every %lld s (simulated clock), %lld x %lld px, %zu load steps, data %s\n", epochs,
              (long long)cfg.schedule_interval_s, (long long)cfg.capacities.image_width,
              (long long)cfg.capacities.image_height, opt.loads_mm.size(), data.c_str());
  std::printf("%6s %-8s %6s %5s %10s %12s  %s\n", "epoch", "status", "feat", "alarm", "VmRSS kB", "live heap B",
              "allocations this epoch (operator new + malloc-family): own / OpenCV / C libraries / simulated devices");
  long rss_first = 0, rss_last = 0;
  long long live_first = 0, live_last = 0;
  int failed = 0;
  for (long n = 1; n <= epochs; ++n) {
    if (n > 1) cyc.sleep_until_next();
    bench::alloc_reset();
    bench::alloc_counting(true);
    const auto& e = cyc.run_epoch_now();
    bench::alloc_counting(false);
    if (e.record.status != "ok") ++failed;
    const long rss = rss_kb();
    const long long live = bench::alloc_live_bytes();
    if (n == 2) rss_first = rss, live_first = live;
    rss_last = rss, live_last = live;
    if (n == 2 || n % 50 == 0 || n == epochs || e.record.status != "ok") {
      size_t calls[bench::kAllocSources];
      for (int k = 0; k < bench::kAllocSources; ++k) {
        const auto c = bench::alloc_counts(AllocSource(k));
        calls[k] = c.news + c.mallocs;
      }
      std::printf("%6ld %-8s %6lld %5s %10ld %12lld  %zu / %zu / %zu / %zu%s%s\n", n, e.record.status.c_str(),
                  (long long)e.record.features, e.record.alarm ? "yes" : "no", rss, live, calls[0], calls[1], calls[2],
                  calls[3], e.record.reason.empty() ? "" : "  ", e.record.reason.c_str());
      std::fflush(stdout);
    }
  }
  std::printf("cycle_soak: VmRSS %ld kB at epoch 2, %ld kB at epoch %ld (%+ld kB); live heap %lld -> %lld bytes (%+lld); "
              "%d epochs not ok\n",
              rss_first, rss_last, epochs, rss_last - rss_first, live_first, live_last, live_last - live_first, failed);
  if (temp) {
    std::error_code ec;
    fs::remove_all(data, ec);
  }
  return 0;
}
