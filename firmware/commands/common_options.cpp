#include "firmware/commands/common_options.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <thread>

#include "core/common/strings.hpp"
#include "core/io/image_file.hpp"

namespace firmware::commands {

int default_threads() {
  const unsigned n = std::thread::hardware_concurrency();  // 0: unknown
  return int(std::clamp(n, 1u, 64u));
}

void append_matcher_options(std::vector<core::OptionSpec>& specs) {
  specs.push_back({"detector", true, "orb (default), akaze, brisk, sift or kaze", "NAME"});
  specs.push_back({"max-disp-px", true, "motion gate in pixels (default 40)", "N"});
  specs.push_back({"max-disp-mm", true, "motion gate in mm on the object (overrides --max-disp-px)", "N"});
  specs.push_back({"roi", true, "mask image (nonzero = use) or polygon file (u v per line)", "FILE"});
  specs.push_back({"threads", true, "worker threads (default: the machine's cores)", "N"});
  specs.push_back({"global-stage", true, "auto (default: when the prediction fails), off or always", "MODE"});
  specs.push_back({"max-features", true, "features per image (default 20000)", "N"});
  specs.push_back({"grow-subsets", false, "grow a subset up to 61 px where the texture is weak (about +50 % CPU)", ""});
}

std::string read_matcher_options(const core::CliArgs& args, core::pipeline::ProcessorConfig& cfg) {
  auto& m = cfg.matcher;
  if (auto name = args.get("global-stage")) {
    auto g = core::matching::parse_global_stage(*name);
    if (!g) return "--global-stage: " + g.message();
    m.global_stage = *g;
  }
  if (auto name = args.get("detector")) {
    auto d = core::matching::parse_detector(*name);
    if (!d) return d.message();
    m.detector = *d;
  }
  auto disp_px = args.get_double("max-disp-px", m.max_disp_px);
  auto disp_mm = args.get_double("max-disp-mm", 0);
  auto threads = args.get_long("threads", default_threads());
  auto features = args.get_long("max-features", m.max_features);
  if (!disp_px) return disp_px.message();
  if (!disp_mm) return disp_mm.message();
  if (!threads) return threads.message();
  if (!features) return features.message();
  if (!(*disp_px > 0)) return "--max-disp-px must be positive";
  if (args.has("max-disp-mm") && !(*disp_mm > 0)) return "--max-disp-mm must be positive";
  if (*threads < 1 || *threads > 64) return "--threads must be between 1 and 64";
  if (*features < 10 || *features > 200000) return "--max-features must be between 10 and 200000";
  m.max_disp_px = *disp_px;
  cfg.max_disp_mm = *disp_mm;
  m.threads = int(*threads);
  m.max_features = int(*features);
  m.grow_subsets = args.has("grow-subsets");
  return {};
}

std::string read_roi_option(const core::CliArgs& args, cv::Size size, cv::Mat& roi) {
  roi.release();
  auto file = args.get("roi");
  if (!file) return {};
  const std::string ext = std::filesystem::path(*file).extension().string();
  if (ext == ".txt" || ext == ".csv" || ext == ".poly") {
    std::ifstream in(*file);
    if (!in) return *file + ": cannot read the ROI polygon";
    std::vector<cv::Point> poly;
    std::string line;
    for (int lineno = 1; std::getline(in, line); ++lineno) {
      for (char& c : line)
        if (c == ',') c = ' ';
      std::istringstream ls(line);
      double u, v;
      std::string first;
      if (!(ls >> first) || first[0] == '#') continue;
      std::istringstream row(line);
      if (!(row >> u >> v)) return *file + ":" + std::to_string(lineno) + ": expected a vertex 'u v'";
      poly.emplace_back(cvRound(u), cvRound(v));
    }
    if (poly.size() < 3) return *file + ": an ROI polygon needs at least 3 vertices";
    roi = cv::Mat::zeros(size, CV_8U);
    cv::fillPoly(roi, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(255));
    return {};
  }
  cv::Mat m;
  if (auto st = core::io::read_grey_image(*file, m); !st) return st.message();
  if (m.size() != size)
    return *file + ": ROI mask is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) + ", the image is " +
           std::to_string(size.width) + "x" + std::to_string(size.height);
  roi = m > 0;
  return {};
}

std::string safe_file_name(const std::string& id) { return core::safe_file_name(id); }

}  // namespace firmware::commands
