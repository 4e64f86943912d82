#include "core/io/point_cloud.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdio>
#include <cstring>

#include "core/io/cloud_readers.hpp"
#include "core/io/las_header.hpp"
#include "core/io/mapped_file.hpp"

namespace core::io {

IoStatus read_point_cloud(const std::filesystem::path& file, PointCloud& out) {
  return read_point_cloud(file.c_str(), out);
}

IoStatus read_point_cloud(const char* file, PointCloud& out) {
  // The extension as std::filesystem::path::extension() gives it, compared in lower case.
  const std::string_view path(file);
  const std::string_view name = path.substr(path.rfind('/') + 1);  // npos + 1: all of it
  const size_t dot = name.rfind('.');
  const std::string_view ext = dot == std::string_view::npos || dot == 0 || name == ".." ? std::string_view()
                                                                                        : name.substr(dot);
  char lower[8] = "";
  if (ext.size() < sizeof lower)
    std::transform(ext.begin(), ext.end(), lower, [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const std::string_view e(lower);
  IoStatus (*reader)(FileName, std::string_view, PointCloud&) = nullptr;
  if (e == ".ply")
    reader = read_ply;
  else if (e == ".pts")
    reader = read_pts;
  else if (e == ".ptx")
    reader = read_ptx;
  else if (e == ".xyz" || e == ".txt")
    reader = read_xyz;
  else if (e == ".las")
    reader = read_las;
  else if (e == ".laz")
    return fail(IoError::Unsupported, strprintf("%s: %s", file, kLazAdvice));
  else if (e == ".e57")
    reader = read_e57;
  else
    return fail(IoError::Unsupported,
                strprintf("%s: unsupported point-cloud extension \"%.*s\" (expected .ply, .pts, "
                          ".ptx, .xyz, .txt, .las or .e57)",
                          file, int(ext.size()), ext.data()));
  out.points.clear();
  if (out.extent) out.extent->clear();
  MappedFile mapped;
  if (auto s = mapped.open(file); !s) return s;
  if (out.progress) out.progress->begin(0);  // the readers that know the count say it
  IoStatus s = reader(file, mapped.text(), out);
  if (out.progress) out.progress->end();
  if (!s) {
    out.points.clear();
    if (out.extent) out.extent->clear();
  }
  return s;
}

IoStatus write_ply(const std::filesystem::path& file, const PointCloud& cloud) {
  std::FILE* f = std::fopen(file.c_str(), "wb");
  if (!f) return fail(IoError::Write, strprintf("%s: cannot open for writing", file.c_str()));
  bool ok = std::fprintf(f,
                         "ply\nformat binary_little_endian 1.0\ncomment rgbdmon\n"
                         "element vertex %zu\nproperty double x\nproperty double y\n"
                         "property double z\nend_header\n",
                         cloud.points.size()) > 0;
  constexpr size_t kChunk = 1024;  // points per fwrite
  unsigned char buf[kChunk * 24];
  for (size_t i = 0; ok && i < cloud.points.size(); i += kChunk) {
    const size_t n = std::min(kChunk, cloud.points.size() - i);
    for (size_t k = 0; k < n; ++k) {
      const Eigen::Vector3d w = cloud.world(i + k);
      for (int a = 0; a < 3; ++a) {
        unsigned char* p = buf + 24 * k + 8 * a;
        std::memcpy(p, &w[a], 8);
        if constexpr (std::endian::native == std::endian::big) std::reverse(p, p + 8);
      }
    }
    ok = std::fwrite(buf, 24, n, f) == n;
  }
  if (std::fclose(f) != 0 || !ok)
    return fail(IoError::Write, strprintf("%s: write failed", file.c_str()));
  return {};
}

}  // namespace core::io
