#pragma once
// An epoch bundle read from its files (epoch.json, the grey image, the scan) for the tests
// that run core::pipeline::EpochProcessor on simulated bundles (tests/core/pipeline,
// tests/e2e). load_epoch() asserts with gtest, so call it through ASSERT_NO_FATAL_FAILURE.
#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/core.hpp>

#include "core/io/epoch_bundle.hpp"
#include "core/io/image_file.hpp"
#include "core/io/point_cloud.hpp"
#include "core/pipeline/epoch_processor.hpp"

namespace rgbdmon_test {

struct LoadedEpoch {
  explicit LoadedEpoch(size_t scan_capacity) : cloud(scan_capacity) {}
  core::io::EpochMeta meta;
  cv::Mat grey;
  core::io::PointCloud cloud;
  core::pipeline::EpochInput input() const { return {&meta, &grey, &cloud, nullptr}; }
};

inline void load_epoch(const std::filesystem::path& dir, LoadedEpoch& e) {
  auto m = core::io::read_epoch_meta(dir);
  ASSERT_TRUE(m.ok()) << m.message();
  e.meta = *m;
  ASSERT_TRUE(core::io::read_grey_image(e.meta.image_file, e.grey).ok());
  e.cloud.origin = e.meta.station;
  auto st = core::io::read_point_cloud(e.meta.scan_file, e.cloud);
  ASSERT_TRUE(st.ok()) << st.message();
}

}  // namespace rgbdmon_test
