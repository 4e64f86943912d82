// rgbdmon process --reference A --current B --out OUT: the RGB+D method on two epoch bundles.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "core/common/cli_args.hpp"
#include "core/io/epoch_bundle.hpp"
#include "core/io/image_file.hpp"
#include "core/io/point_cloud.hpp"
#include "core/matching/matching.hpp"
#include "core/pipeline/epoch_processor.hpp"
#include "core/report/displacement_table.hpp"
#include "core/report/deflection_plot.hpp"
#include "core/report/dh_map.hpp"
#include "core/report/pictures.hpp"
#include "core/report/summary_json.hpp"
#include "firmware/commands/commands.hpp"
#include "firmware/commands/common_options.hpp"
#include "firmware/cycle/progress.hpp"
#include "firmware/version.hpp"

namespace firmware::commands {
namespace fs = std::filesystem;

namespace {

const char* kName = "process";

// Progress on a terminal (stderr a tty): the pipeline reads its Deadline's clock between
// its stages and every 64 items of its loops; this clock, with no limit, also prints the
// stage, the time since the start and how far the processor got (EpochProcessor::progress)
// at most once a second (on the calling thread only: worker threads just read the clock),
// in the cycle's words (format_progress). Nothing is allocated.
struct ProgressClock {
  const core::pipeline::EpochProcessor* processor = nullptr;
  const char* stage = "";
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now(), last = start;
  std::thread::id thread = std::this_thread::get_id();

  static core::Deadline::Ticks now(const void* self) {
    auto& p = *static_cast<ProgressClock*>(const_cast<void*>(self));
    const auto t = std::chrono::steady_clock::now();
    if (std::this_thread::get_id() == p.thread && t - p.last >= std::chrono::seconds(1)) {
      p.last = t;
      const cycle::Progress now{p.stage, std::chrono::duration_cast<std::chrono::milliseconds>(t - p.start),
                                p.processor ? p.processor->progress() : NAN};
      char text[96];
      std::fprintf(stderr, "rgbdmon process: %s\n", cycle::format_progress(now, text, sizeof text));
    }
    return t.time_since_epoch();
  }
  core::Deadline deadline(const char* s) {
    stage = s;
    return core::Deadline::at(core::Deadline::Ticks::max(), std::chrono::milliseconds(0), &now, this);
  }
};

int error(const std::string& msg) {
  std::fprintf(stderr, "rgbdmon process: %s\n", msg.c_str());
  return 1;
}

struct Epoch {
  core::io::EpochMeta meta;
  cv::Mat grey;
  core::io::PointCloud cloud;
  explicit Epoch(size_t max_points) : cloud(max_points) {}
};

// Reads a bundle: epoch.json, the image, the scan (origin = the station).
std::string load(const fs::path& dir, Epoch& e) {
  auto meta = core::io::read_epoch_meta(dir);
  if (!meta) return meta.message();
  e.meta = std::move(meta.value());
  if (auto st = core::io::read_grey_image(e.meta.image_file, e.grey); !st) return st.message();
  e.cloud.origin = e.meta.station;
  if (auto st = core::io::read_point_cloud(e.meta.scan_file, e.cloud); !st) return st.message();
  return {};
}

}  // namespace

int process_main(int argc, char** argv) {
  std::vector<core::OptionSpec> specs{
      {"reference", true, "reference epoch bundle (directory with epoch.json)", "DIR"},
      {"current", true, "current epoch bundle", "DIR"},
      {"out", true, "output directory (created)", "DIR"},
      {"alpha", true, "significance level of the per-point test (default 0.05)", "P"},
      {"max-scan-points", true, "capacity of a scan (default 4000000)", "N"},
      {"no-pictures", false, "skip the PNG pictures"},
  };
  append_matcher_options(specs);
  auto args = core::CliArgs::parse(argc, argv, 2, specs, 0);
  if (!args) return error(args.message());
  if (args->help()) {
    std::printf("%s", core::CliArgs::usage(kName, "--reference DIR --current DIR --out DIR [options]",
                                           "Measures the 3D displacement of every matched feature between a reference\n"
                                           "and a current epoch bundle (rgbd-epoch/1): fuses each scan into its image\n"
                                           "(D channel), matches features with sub-pixel refinement, and writes\n"
                                           "OUT/displacements.csv, OUT/summary.json and pictures (dh_map.png: points\n"
                                           "coloured by dh; deflection.png: dh along the element; vectors.png,\n"
                                           "dh_histogram.png, lvdt_residuals.png where an LVDT is in both bundles).",
                                           specs)
                          .c_str());
    return 0;
  }
  for (const char* req : {"reference", "current", "out"})
    if (!args->has(req)) return error(std::string("missing --") + req + " (see --help)");

  core::pipeline::ProcessorConfig cfg;
  if (auto st = read_matcher_options(*args, cfg); !st.empty()) return error(st);
  auto alpha = args->get_double("alpha", 0.05);
  auto max_points = args->get_long("max-scan-points", 4000000);
  if (!alpha) return error(alpha.message());
  if (!max_points) return error(max_points.message());
  if (!(*alpha > 0 && *alpha < 1)) return error("--alpha must be between 0 and 1");
  if (*max_points < 1) return error("--max-scan-points must be positive");
  cfg.alpha = *alpha;

  const size_t capacity = static_cast<size_t>(*max_points);
  Epoch ref{capacity}, cur{capacity};
  if (auto e = load(*args->get("reference"), ref); !e.empty()) return error(e);
  if (auto e = load(*args->get("current"), cur); !e.empty()) return error(e);
  cv::Mat roi;
  if (auto e = read_roi_option(*args, ref.grey.size(), roi); !e.empty()) return error(e);

  cfg.capacities.max_width = std::max(ref.grey.cols, cur.grey.cols);
  cfg.capacities.max_height = std::max(ref.grey.rows, cur.grey.rows);
  cfg.capacities.max_points = size_t(*max_points);
  if (ref.meta.range_sigma_mm) cfg.fusion.range_sigma_mm = *ref.meta.range_sigma_mm;

  const fs::path out = *args->get("out");
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return error("cannot create " + out.string() + ": " + ec.message());

  const auto t0 = std::chrono::steady_clock::now();
  core::pipeline::EpochProcessor proc(cfg);
  core::pipeline::EpochResult result;
  proc.reserve(result);
  const core::pipeline::EpochInput ref_in{&ref.meta, &ref.grey, &ref.cloud, roi.empty() ? nullptr : &roi};
  const core::pipeline::EpochInput cur_in{&cur.meta, &cur.grey, &cur.cloud, roi.empty() ? nullptr : &roi};
  ProgressClock progress;
  progress.processor = &proc;
  const bool tty = isatty(STDERR_FILENO);
  if (auto st = proc.set_reference(ref_in, tty ? progress.deadline("reference") : core::Deadline{}); !st)
    return error(st.message());
  if (auto st = proc.process(cur_in, result, tty ? progress.deadline("current") : core::Deadline{}); !st)
    return error(st.message());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  core::report::RunInfo info;
  info.detector = core::matching::to_string(cfg.matcher.detector);
  info.reference_epoch = ref.meta.epoch;
  info.current_epoch = cur.meta.epoch;
  info.software_version = std::string("rgbdmon ") + kVersion;
  info.threads = cfg.matcher.threads;
  info.seconds = seconds;
  if (auto st = core::report::write_displacements_csv(out / "displacements.csv", result); !st)
    return error(st.message());
  if (auto st = core::report::write_process_summary(out / "summary.json", info, result); !st)
    return error(st.message());
  if (!args->has("no-pictures")) {
    if (auto st = core::report::write_vector_plot(out / "vectors.png", cur.grey, result); !st)
      return error(st.message());
    if (auto st = core::report::write_dh_map((out / "dh_map.png").c_str(), ref.grey, result); !st)
      return error(st.message());
    if (auto st = core::report::write_deflection_plot((out / "deflection.png").c_str(), result, cur.meta.sensors,
                                                      nullptr, nullptr);
        !st)
      return error(st.message());
    std::vector<double> dh;
    dh.reserve(result.points.size());
    for (const auto& p : result.points) dh.push_back(p.d_mm.z());
    if (auto st = core::report::write_histogram(out / "dh_histogram.png", dh, "dh (mm)"); !st)
      return error(st.message());
    for (const auto& c : result.lvdt) {
      if (c.features == 0) continue;
      // residual of each feature near the sensor: its displacement along the sensor axis
      // minus the sensor's change
      std::vector<double> res;
      for (const auto& sr : ref.meta.sensors) {
        if (sr.id != c.id || !sr.position) continue;
        for (const auto& p : result.points)
          if ((p.ref_world - *sr.position).norm() <= cfg.lvdt_radius_m)
            res.push_back(p.d_mm.dot(sr.axis.normalized()) - c.sensor_mm);
      }
      if (auto st = core::report::write_histogram(out / ("lvdt_residuals_" + safe_file_name(c.id) + ".png"), res,
                                                  "feature - " + c.id + " (mm)");
          !st)
        return error(st.message());
    }
  }
  std::printf("%s -> %s: %zu displacements (%d candidates), dh mean %.4f mm sd %.4f mm, %d significant, %.3f s\n",
              ref.meta.epoch.c_str(), cur.meta.epoch.c_str(), result.points.size(), result.match_stats.candidates,
              result.dh.mean, result.dh.sd, result.significant, seconds);
  return 0;
}

}  // namespace firmware::commands
