#pragma once
// The per-format point-cloud readers behind read_point_cloud() (internal to core/io). Each
// parses the whole mapped file `data` into `out` (already cleared) and reports the first
// problem with the file and the line (ascii) or byte offset (binary); on error the caller
// clears `out`, so no partial cloud escapes.
#include <filesystem>
#include <string_view>

#include "core/common/strings.hpp"
#include "core/io/point_cloud.hpp"

namespace core::io {

// The file a reader names in its messages: a std::filesystem::path or, on the per-epoch
// path where building a path object would allocate, a C string (core::PathBuffer::c_str()).
class FileName {
 public:
  FileName(const char* s) : s_(s) {}
  FileName(const std::filesystem::path& p) : s_(p.c_str()) {}
  const char* c_str() const { return s_; }

 private:
  const char* s_;
};

IoStatus read_ply(FileName file, std::string_view data, PointCloud& out);
IoStatus read_pts(FileName file, std::string_view data, PointCloud& out);
IoStatus read_ptx(FileName file, std::string_view data, PointCloud& out);
IoStatus read_xyz(FileName file, std::string_view data, PointCloud& out);
IoStatus read_las(FileName file, std::string_view data, PointCloud& out);
IoStatus read_e57(FileName file, std::string_view data, PointCloud& out);  // e57_reader.cpp

// Stores the world point (x, y, z) as a float offset from out.origin (the difference is
// formed in double) and in *out.extent if set; false when the reserved capacity is full.
// Every 4096 points it advances *out.progress (announce_points() gave the total).
inline bool push_world(PointCloud& out, double x, double y, double z) {
  if (out.extent) out.extent->add(x, y, z);
  if (out.progress && (out.points.size() & 4095u) == 4095u) out.progress->advance_to(out.points.size() + 1);
  return out.points.try_emplace(static_cast<float>(x - out.origin.x()),
                                static_cast<float>(y - out.origin.y()),
                                static_cast<float>(z - out.origin.z()));
}

// The number of points the file announces (its header), for *out.progress.
inline void announce_points(PointCloud& out, uint64_t points) {
  if (out.progress) out.progress->begin(points);
}

// "<file>:<line>: <what>" for ascii formats.
inline Error<IoError> line_error(IoError code, FileName file, size_t line,
                                 const std::string& what) {
  return fail(code, strprintf("%s:%zu: %s", file.c_str(), line, what.c_str()));
}

inline Error<IoError> capacity_error(FileName file, size_t line,
                                     const PointCloud& out) {
  return line_error(
      IoError::CapacityExceeded, file, line,
      strprintf("more points than the reserved capacity of %zu", out.points.capacity()));
}

}  // namespace core::io
