#pragma once
// The epoch bundle of shared/contract/epoch-bundle.md (format "rgbd-epoch/1"):
// <dir>/epoch.json + image.* + scan.*.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/camera.hpp"
#include "core/io/io_error.hpp"

namespace core::io {

inline constexpr const char* kEpochFormat = "rgbd-epoch/1";  // epoch.json's "format"

struct SensorReading {
  std::string id;
  std::string kind;                        // "lvdt", ...
  std::optional<geometry::Vec3> position;  // world
  geometry::Vec3 axis = geometry::Vec3(0, 0, -1);
  std::optional<double> reading_mm;  // absent or null = no valid reading
};

struct EpochMeta {
  std::filesystem::path dir;  // the bundle directory
  std::string epoch;          // id
  std::string time;           // ISO 8601
  geometry::Vec3 station = geometry::Vec3::Zero();
  std::filesystem::path image_file;  // resolved against dir
  std::filesystem::path scan_file;   // resolved against dir
  std::optional<double> range_sigma_mm;
  geometry::Camera camera;
  std::vector<SensorReading> sensors;
};

// Reads <dir>/epoch.json. Required keys missing: MissingKey ("epoch.json: missing key
// "camera.fx" (<path>)"); wrong type or out of range (width/height/fx/fy/pixel angle not
// > 0, rotation not orthonormal within 1e-6 or det != +1): BadValue naming the key, the file
// and the line; format other than "rgbd-epoch/1" or an unknown camera model: Unsupported;
// JSON syntax: Parse with line and column. Extra keys are ignored. A pixel-angle camera
// gives either "center" or the telescope angles + "offset" (centre via
// geometry::camera_center_from_offset). Image and scan paths are resolved against dir and
// must exist (else NotFound naming the path).
IoResult<EpochMeta> read_epoch_meta(const std::filesystem::path& dir);

// Writes <meta.dir>/epoch.json (image and scan files are written by the caller; dir is
// created if needed; the file appears atomically). The camera is written in its own model,
// a pixel-angle camera with its centre; file names are written relative to dir.
IoStatus write_epoch_meta(const EpochMeta& meta);

}  // namespace core::io
