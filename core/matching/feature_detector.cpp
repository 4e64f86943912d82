#include "core/matching/feature_detector.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/opencv_scope.hpp"
#include "core/common/strings.hpp"

namespace core::matching {

namespace {

constexpr int kOversample = 3;  // raw detections per kept feature
// Tiles overlap their bucket by this margin: every point of a bucket lies at least ORB's
// edge threshold (31 px, one pyramid level) inside the tile.
constexpr int kTileMargin = 32;

// ORB and SIFT keep a fixed number of the strongest responses: run over the whole image,
// strong texture would take them all, so they run per bucket. AKAZE, BRISK and KAZE keep
// everything above a threshold and run once over the image.
bool capped(Detector d) { return d == Detector::Orb || d == Detector::Sift; }

cv::Ptr<cv::Feature2D> make_detector(const MatcherConfig& cfg, int raw) {
  switch (cfg.detector) {
    case Detector::Orb:
      // One pyramid level: epochs of a monitored structure differ little in scale, a keypoint
      // of a coarse level is only located to its level's pixel size, and the coarse levels
      // cost detection time, pyramid memory and allocations (the 5 MP beam, 4 levels -> 1:
      // 3820 / 3679 / 3572 -> 4094 / 4002 / 4001 features on the beam, the same dh sd,
      // smaller maxima; 1.29 -> 0.77 CPU s per epoch). A low FAST threshold finds features
      // in low-contrast regions too.
      return cv::ORB::create(raw, 1.2f, 1, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31, 5);
    case Detector::Akaze:
      return cv::AKAZE::create(cv::AKAZE::DESCRIPTOR_MLDB, 0, 3, 0.0003f, 4, 4);
    case Detector::Brisk: return cv::BRISK::create(15, 3);
    case Detector::Sift: return cv::SIFT::create(raw);
    case Detector::Kaze: return cv::KAZE::create(false, false, 0.0003f, 4, 4);
  }
  return {};
}

int bucket_quota(const MatcherConfig& cfg) {
  const int cells = std::max(1, cfg.grid_cols) * std::max(1, cfg.grid_rows);
  return std::max(1, cfg.max_features / cells);
}

// Detections asked of a capped detector per tile (a tile is larger than its bucket by the
// margin, sized for the largest image); 0 for the uncapped ones.
int raw_count(const MatcherConfig& cfg, int max_width, int max_height) {
  if (!capped(cfg.detector)) return 0;
  const double bw = double(max_width) / std::max(1, cfg.grid_cols);
  const double bh = double(max_height) / std::max(1, cfg.grid_rows);
  const double tile_area = std::min(bw + 2 * kTileMargin, double(max_width)) *
                           std::min(bh + 2 * kTileMargin, double(max_height));
  return int(std::ceil(bucket_quota(cfg) * kOversample * tile_area / (bw * bh)));
}

}  // namespace

FeatureDetector::FeatureDetector(const MatcherConfig& cfg, int border, int max_width, int max_height,
                                 int threads)
    : cfg_(cfg), border_(border) {
  const int raw = raw_count(cfg, max_width, max_height);
  threads = std::max(1, threads);
  for (int t = 0; t < threads; ++t) impls_.push_back(make_detector(cfg, raw));
  all_.reserve(size_t(cfg.max_features) * kOversample * 2);
  tile_.resize(size_t(threads));
  found_.resize(size_t(threads));
  errors_.resize(size_t(threads));
  for (int t = 0; t < threads; ++t) {
    tile_[size_t(t)].reserve(size_t(raw) * 2);
    found_[size_t(t)].reserve(all_.capacity());
  }
  order_.reserve(all_.capacity());
  taken_per_cell_.reserve(size_t(cfg.grid_cols) * size_t(cfg.grid_rows));
}

bool FeatureDetector::binary() const { return impls_[0]->descriptorType() == CV_8U; }

void FeatureDetector::select_per_bucket(int width, int height, std::vector<cv::KeyPoint>& out) {
  const int cols = std::max(1, cfg_.grid_cols), rows = std::max(1, cfg_.grid_rows);
  const size_t cells = size_t(cols) * size_t(rows);
  const int quota = bucket_quota(cfg_);
  auto cell_of = [&](const cv::KeyPoint& k) {
    const int cx = std::min(cols - 1, int(k.pt.x * float(cols) / float(width)));
    const int cy = std::min(rows - 1, int(k.pt.y * float(rows) / float(height)));
    return size_t(cy) * size_t(cols) + size_t(cx);
  };
  order_.resize(all_.size());
  for (size_t i = 0; i < all_.size(); ++i) order_[i] = int(i);
  std::sort(order_.begin(), order_.end(),
            [&](int a, int b) { return all_[size_t(a)].response > all_[size_t(b)].response; });
  taken_per_cell_.assign(cells, 0);
  out.clear();
  // Pass 1: up to the quota per bucket, strongest first. Pass 2: fill up by response.
  size_t leftovers = 0;
  for (int i : order_) {
    int& taken = taken_per_cell_[cell_of(all_[size_t(i)])];
    if (taken < quota && out.size() < size_t(cfg_.max_features)) {
      ++taken;
      out.push_back(all_[size_t(i)]);
    } else {
      order_[leftovers++] = i;  // order is preserved: leftovers <= current position
    }
  }
  for (size_t j = 0; j < leftovers && out.size() < size_t(cfg_.max_features); ++j)
    out.push_back(all_[size_t(order_[j])]);
}

Status<MatchError> FeatureDetector::detect_per_bucket(const cv::Mat& grey, const cv::Mat& mask, WorkerPool& pool) {
  const int cols = std::max(1, cfg_.grid_cols), rows = std::max(1, cfg_.grid_rows);
  const cv::Rect image(0, 0, grey.cols, grey.rows);
  const int threads = std::min(pool.threads(), int(impls_.size()));
  // contiguous bucket ranges per thread, concatenated in thread order: the same keypoints in
  // the same order as one thread would find
  auto body = [&](int t, size_t b, size_t e) {
    auto& found = found_[size_t(t)];
    auto& tile_kp = tile_[size_t(t)];
    found.clear();
    errors_[size_t(t)].clear();
    try {
      for (size_t i = b; i < e; ++i) {
        const int bx = int(i) % cols, by = int(i) / cols;
        const cv::Rect bucket(cv::Point(bx * grey.cols / cols, by * grey.rows / rows),
                              cv::Point((bx + 1) * grey.cols / cols, (by + 1) * grey.rows / rows));
        const cv::Rect tile =
            (bucket + cv::Point(-kTileMargin, -kTileMargin) + cv::Size(2 * kTileMargin, 2 * kTileMargin)) & image;
        tile_kp.clear();
        {
          const OpenCvScope cv_scope;
          impls_[size_t(t)]->detect(grey(tile), tile_kp, mask.empty() ? cv::Mat() : mask(tile));
        }
        for (cv::KeyPoint k : tile_kp) {
          k.pt += cv::Point2f(float(tile.x), float(tile.y));
          if (bucket.contains(cv::Point(int(k.pt.x), int(k.pt.y)))) found.push_back(k);
        }
      }
    } catch (const cv::Exception& ex) {
      errors_[size_t(t)] = ex.what();
    }
  };
  if (threads == pool.threads())
    pool.run(size_t(cols) * size_t(rows), body);
  else
    body(0, 0, size_t(cols) * size_t(rows));
  for (int t = 0; t < threads; ++t) {
    if (!errors_[size_t(t)].empty())
      return fail(MatchError::OpenCv, strprintf("%s detection: %s", to_string(cfg_.detector), errors_[size_t(t)].c_str()));
    all_.insert(all_.end(), found_[size_t(t)].begin(), found_[size_t(t)].end());
  }
  return {};
}

Status<MatchError> FeatureDetector::detect(const cv::Mat& grey, const cv::Mat& mask, WorkerPool& pool,
                                           std::vector<cv::KeyPoint>& keypoints,
                                           cv::Mat& descriptors) {
  all_.clear();
  if (capped(cfg_.detector))
    if (auto st = detect_per_bucket(grey, mask, pool); !st) return st;
  try {
    if (!capped(cfg_.detector)) {
      const OpenCvScope cv_scope;
      impls_[0]->detect(grey, all_, mask);
    }
    const float lo = float(border_);
    const float hi_x = float(grey.cols - 1 - border_), hi_y = float(grey.rows - 1 - border_);
    all_.erase(std::remove_if(all_.begin(), all_.end(),
                              [&](const cv::KeyPoint& k) {
                                return k.pt.x < lo || k.pt.y < lo || k.pt.x > hi_x || k.pt.y > hi_y;
                              }),
               all_.end());
    if (all_.empty())
      return fail(MatchError::NoFeatures,
                  strprintf("%s found no features in the %dx%d image (inside the mask and %d px "
                            "from the border)",
                            to_string(cfg_.detector), grey.cols, grey.rows, border_));
    select_per_bucket(grey.cols, grey.rows, keypoints);
    const OpenCvScope cv_scope;
    impls_[0]->compute(grey, keypoints, descriptors);
  } catch (const cv::Exception& e) {
    return fail(MatchError::OpenCv, strprintf("%s detection: %s", to_string(cfg_.detector), e.what()));
  }
  if (keypoints.empty())
    return fail(MatchError::NoFeatures, strprintf("%s computed no descriptors", to_string(cfg_.detector)));
  return {};
}

}  // namespace core::matching
