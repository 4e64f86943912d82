// epoch_bench --reference DIR --current DIR [--threads N] [--epochs N] [benchmark flags]
//
// Per-epoch figures of the measurement core on two epoch bundles: wall time by stage and in
// total (median over --epochs runs), with the reference cached and without, peak RSS, and the
// heap allocations of one epoch after warm-up (C++ operator new and C malloc-family calls
// counted apart, and by stage, so OpenCV's internal temporaries are told from the project's
// own). Then Google Benchmark runs of the stages.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "core/io/epoch_bundle.hpp"
#include "core/io/image_file.hpp"
#include "core/io/point_cloud.hpp"
#include "core/pipeline/epoch_processor.hpp"

namespace {

struct Epoch {
  core::io::EpochMeta meta;
  cv::Mat grey;
  core::io::PointCloud cloud{1000000};
};

bool load(const char* dir, Epoch& e) {
  auto m = core::io::read_epoch_meta(dir);
  if (!m) return std::fprintf(stderr, "epoch_bench: %s\n", m.message().c_str()), false;
  e.meta = *m;
  if (auto s = core::io::read_grey_image(e.meta.image_file, e.grey); !s)
    return std::fprintf(stderr, "epoch_bench: %s\n", s.message().c_str()), false;
  e.cloud.origin = e.meta.station;
  if (auto s = core::io::read_point_cloud(e.meta.scan_file, e.cloud); !s)
    return std::fprintf(stderr, "epoch_bench: %s\n", s.message().c_str()), false;
  return true;
}

double peak_rss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;
}

double current_rss_mb() {
  FILE* f = std::fopen("/proc/self/statm", "r");
  long pages = 0, resident = 0;
  if (f) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return resident * 4096.0 / (1024.0 * 1024.0);
}

// CPU seconds of the whole process (all threads): with one thread a figure that a machine
// loaded by other jobs inflates far less than the wall time.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Epoch g_ref, g_cur;
core::pipeline::ProcessorConfig g_cfg;

}  // namespace

int main(int argc, char** argv) {
  const char* ref_dir = nullptr;
  const char* cur_dir = nullptr;
  int threads = 1, epochs = 5;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--reference") && i + 1 < argc) ref_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--current") && i + 1 < argc) cur_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--epochs") && i + 1 < argc) epochs = std::max(1, std::atoi(argv[++i]));
    else rest.push_back(argv[i]);
  }
  if (!ref_dir || !cur_dir) {
    std::fprintf(stderr, "usage: epoch_bench --reference DIR --current DIR [--threads N] [--epochs N] [benchmark flags]\n");
    return 2;
  }
  if (!load(ref_dir, g_ref) || !load(cur_dir, g_cur)) return 1;
  const double rss_loaded = current_rss_mb();

  g_cfg.capacities.max_width = g_ref.grey.cols;
  g_cfg.capacities.max_height = g_ref.grey.rows;
  g_cfg.capacities.max_points = 1000000;
  g_cfg.matcher.threads = threads;
  if (g_ref.meta.range_sigma_mm) g_cfg.fusion.range_sigma_mm = *g_ref.meta.range_sigma_mm;
  const core::pipeline::EpochInput ref{&g_ref.meta, &g_ref.grey, &g_ref.cloud, nullptr};
  const core::pipeline::EpochInput cur{&g_cur.meta, &g_cur.grey, &g_cur.cloud, nullptr};

  std::vector<double> t_ref, t_fusion, t_match, t_disp, t_epoch, cpu_ref, cpu_epoch;
  core::pipeline::EpochResult result;
  {
    core::pipeline::EpochProcessor proc(g_cfg);
    proc.reserve(result);
    const double rss_constructed = current_rss_mb();
    for (int i = 0; i < epochs; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = cpu_seconds();
      if (auto s = proc.set_reference(ref); !s) return std::fprintf(stderr, "epoch_bench: %s\n", s.message().c_str()), 1;
      t_ref.push_back(seconds_since(t0));
      cpu_ref.push_back(cpu_seconds() - c0);
    }
    const double rss_reference = current_rss_mb();
    for (int i = 0; i < epochs + 1; ++i) {
      const double c0 = cpu_seconds();
      if (auto s = proc.process(cur, result); !s) return std::fprintf(stderr, "epoch_bench: %s\n", s.message().c_str()), 1;
      if (i == 0) continue;  // warm-up
      t_fusion.push_back(result.times.fusion_s);
      t_match.push_back(result.times.matching_s);
      t_disp.push_back(result.times.displacement_s);
      t_epoch.push_back(result.times.total_s);
      cpu_epoch.push_back(cpu_seconds() - c0);
    }
    const double rss_peak = peak_rss_mb(), rss_epochs = current_rss_mb();
    // one epoch after warm-up, allocations counted
    bench::alloc_reset();
    bench::alloc_counting(true);
    const auto s = proc.process(cur, result);
    bench::alloc_counting(false);
    const bench::AllocCounts all = bench::alloc_counts();
    if (!s) return 1;

    std::printf("rgbdmon epoch benchmark: %dx%d image, %zu + %zu scan points, %d thread(s), median of %d\n",
                g_ref.grey.cols, g_ref.grey.rows, g_ref.cloud.points.size(), g_cur.cloud.points.size(), threads,
                epochs);
    std::printf("  %zu displacements, %d candidates, %d reference features\n", result.points.size(),
                result.match_stats.candidates, result.match_stats.ref_features);
    std::printf("  stage                                   seconds\n");
    std::printf("  reference (fusion + features, once)     %.3f\n", median(t_ref));
    std::printf("  fusion of the current scan              %.3f\n", median(t_fusion));
    std::printf("  matching (detect, match, refine)        %.3f\n", median(t_match));
    std::printf("  displacement (D fits, 3D, stats)        %.3f\n", median(t_disp));
    std::printf("  per epoch, reference cached             %.3f\n", median(t_epoch));
    std::printf("  total, reference + epoch (as process)   %.3f\n", median(t_ref) + median(t_epoch));
    std::printf("  CPU seconds (all threads): reference %.3f, per epoch cached %.3f\n", median(cpu_ref),
                median(cpu_epoch));
    std::printf("  peak RSS %.1f MB; resident after loading both epochs %.1f MB, after reserving %.1f MB,\n"
                "    after the reference %.1f MB, after the epochs %.1f MB\n",
                rss_peak, rss_loaded, rss_constructed, rss_reference, rss_epochs);
    std::printf("  heap allocations in one epoch after warm-up: operator new %zu, malloc-family %zu (%.1f MB)\n",
                all.news, all.mallocs, all.bytes / 1e6);
  }
  // by stage, on separate objects: fusion alone, the matcher alone
  {
    core::fusion::DepthFusion fusion(g_cfg.fusion, g_cfg.capacities);
    (void)fusion.build(g_cur.meta.camera, g_cur.cloud);
    bench::alloc_reset();
    bench::alloc_counting(true);
    (void)fusion.build(g_cur.meta.camera, g_cur.cloud);
    bench::alloc_counting(false);
    const auto f = bench::alloc_counts();
    core::matching::ImageMatcher matcher(g_cfg.matcher, g_cfg.capacities.max_width, g_cfg.capacities.max_height);
    core::BoundedVector<core::matching::Match> matches(size_t(g_cfg.matcher.max_features));
    core::matching::MatchStats st;
    (void)matcher.prepare_reference(g_ref.grey, fusion.roi());
    (void)matcher.match(g_cur.grey, fusion.roi(), matches, st);
    bench::alloc_reset();
    bench::alloc_counting(true);
    (void)matcher.match(g_cur.grey, fusion.roi(), matches, st);
    bench::alloc_counting(false);
    const auto m = bench::alloc_counts();
    std::printf("    of which fusion: operator new %zu, malloc-family %zu; matching (OpenCV detector inside): "
                "operator new %zu, malloc-family %zu (%.1f MB)\n",
                f.news, f.mallocs, m.news, m.mallocs, m.bytes / 1e6);
  }

  // Google Benchmark: the stages, reference cached
  static core::pipeline::EpochProcessor* proc = nullptr;
  static core::pipeline::EpochResult* res = nullptr;
  core::pipeline::EpochProcessor p(g_cfg);
  core::pipeline::EpochResult r;
  p.reserve(r);
  (void)p.set_reference(ref);
  proc = &p;
  res = &r;
  static const core::pipeline::EpochInput s_cur = cur;
  static const core::pipeline::EpochInput s_ref = ref;
  benchmark::RegisterBenchmark("epoch/reference_cached", [](benchmark::State& state) {
    for (auto _ : state) benchmark::DoNotOptimize(proc->process(s_cur, *res).ok());
  })->Unit(benchmark::kMillisecond)->Iterations(3);
  benchmark::RegisterBenchmark("epoch/set_reference", [](benchmark::State& state) {
    for (auto _ : state) benchmark::DoNotOptimize(proc->set_reference(s_ref).ok());
  })->Unit(benchmark::kMillisecond)->Iterations(3);
  int bargc = int(rest.size());
  benchmark::Initialize(&bargc, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
