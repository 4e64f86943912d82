#pragma once
// A point cloud in world coordinates, stored as float offsets from a double-precision local
// origin (at 5 m range a float offset resolves 0.3 um; world coordinates may be national
// grid values that float could not hold). The buffer is reserved once, at start-up, with the
// board's scan capacity; readers fill it without growing it.
#include <Eigen/Core>
#include <filesystem>

#include "core/common/bounded_vector.hpp"
#include "core/common/progress_meter.hpp"
#include "core/io/cloud_extent.hpp"
#include "core/io/io_error.hpp"

namespace core::io {

struct PointCloud {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // world coordinates of the local origin
  core::BoundedVector<Eigen::Vector3f> points;       // world minus origin, metres
  // When set, read_point_cloud() also records every point read into *extent, in double
  // (count, first point, bounds exactly as the file gives them; `rgbdmon info`).
  CloudExtent* extent = nullptr;
  // When set, read_point_cloud() reports the points read of the points the file announces
  // (PLY, LAS: their headers' counts; other formats: total 0, not known), every 4096 points,
  // on the reading thread; end() when the read is over.
  core::ProgressMeter* progress = nullptr;

  explicit PointCloud(size_t capacity = 0) : points(capacity) {}
  Eigen::Vector3d world(size_t i) const { return origin + points[i].cast<double>(); }
};

// Reads a point cloud, chosen by extension (case-insensitive), into `out`:
//   .ply      ascii or binary_little_endian; vertex x y z of any scalar PLY type, other
//             properties (scalar or list) and other elements skipped; big endian Unsupported
//   .pts      a count line, then "x y z [intensity [r g b]]"; several such blocks in a row
//   .ptx      Leica PTX, one or more scans; pose applied as p_world = [x y z 1] * M, 0 0 0
//             (no return) skipped
//   .xyz/.txt "x y h" + ignored columns; blank and '#' lines skipped
//   .las      ASPRS LAS 1.0–1.4, point data formats 0–10 (las_header.hpp): X Y Z * scale +
//             offset in double; extra bytes, VLRs and EVLRs skipped; .laz and LAS with the
//             compressed bit are Unsupported with a line that says how to decompress them
//   .e57      ASTM E2807: every data3D scan, pose applied, invalid points dropped (e57_*.hpp)
// The caller sets out.origin (usually the station) and reserves out.points; points are
// stored as float(world - origin), the difference formed in double. The file is memory
// mapped; nothing is allocated. Errors (NotFound, Unreadable, Unsupported, Parse, Truncated,
// CapacityExceeded, MissingKey for a PLY without x/y/z) name the file and the line (ascii)
// or byte offset (binary); on any error out.points is left empty, never partly filled
// (and *out.extent cleared).
IoStatus read_point_cloud(const std::filesystem::path& file, PointCloud& out);
IoStatus read_point_cloud(const char* file, PointCloud& out);  // no path object: per epoch

// Writes binary_little_endian PLY with double x y z (world coordinates).
IoStatus write_ply(const std::filesystem::path& file, const PointCloud& cloud);

}  // namespace core::io
