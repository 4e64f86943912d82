#include "core/io/e57_bundle.hpp"

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <system_error>

#include "core/common/iso_time.hpp"
#include "core/io/e57_reader.hpp"
#include "core/io/point_cloud.hpp"

namespace core::io {

namespace fs = std::filesystem;

namespace {

std::string safe(std::string_view s) { return core::safe_file_name(std::string(s)); }


}  // namespace

IoResult<E57BundleResult> e57_to_bundles(const fs::path& e57, const fs::path& out, size_t max_points) {
  auto info = read_e57_info(e57.c_str());
  if (!info) return info.error();
  if (info->scans.empty()) return fail(IoError::MissingKey, strprintf("%s: no data3D scan for the bundles' scan", e57.c_str()));
  uint64_t total = 0;
  for (const E57ScanInfo& s : info->scans) total += s.points;
  if (total > max_points)
    return fail(IoError::CapacityExceeded, strprintf("%s: %llu points, more than the capacity of %zu", e57.c_str(),
                                                     static_cast<unsigned long long>(total), max_points));
  if (total == 0) return fail(IoError::MissingKey, strprintf("%s: the scans hold no valid point", e57.c_str()));
  E57BundleResult result;
  std::vector<const E57ImageHeader*> pinholes;
  for (const E57ImageHeader& im : info->images) {
    if (im.model == E57ImageModel::Pinhole && im.image.present())
      pinholes.push_back(&im);
    else
      result.skipped.push_back(strprintf("%s: image %d \"%s\": %s representation%s, no contract camera; skipped",
                                         e57.c_str(), im.index, im.name, to_string(im.model),
                                         im.image.present() ? "" : " without a blob"));
  }
  if (pinholes.empty())
    return fail(IoError::MissingKey, strprintf("%s: no pinhole image with a JPEG or PNG blob (an epoch needs one)", e57.c_str()));

  // The scan: every data3D scan, world = E57 file coordinates, origin at the first scan's pose.
  PointCloud cloud(static_cast<size_t>(total));
  cloud.origin = info->scans[0].pose.translation;
  if (auto st = read_point_cloud(e57, cloud); !st) return st.error();

  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return fail(IoError::Write, strprintf("%s: cannot create: %s", out.c_str(), ec.message().c_str()));
  struct stat st {};
  const double mtime = ::stat(e57.c_str(), &st) == 0 ? static_cast<double>(st.st_mtime) : 0.0;
  const std::string stem = safe(e57.stem().string());
  for (const E57ImageHeader* im : pinholes) {
    const std::string name =
        pinholes.size() == 1 ? stem : stem + "-" + (im->name[0] ? safe(im->name) : std::to_string(im->index));
    const auto where = [&](const char* what) {
      return fail(IoError::BadValue, strprintf("%s: image %d \"%s\": %s", e57.c_str(), im->index, im->name, what));
    };
    geometry::PinholeParams p;
    p.width = im->width;
    p.height = im->height;
    if (p.width <= 0 || p.height <= 0) return where("imageWidth and imageHeight must be positive");
    if (!(im->focal_length > 0 && im->pixel_width > 0 && im->pixel_height > 0))
      return where("focalLength, pixelWidth and pixelHeight must be positive");
    p.fx = im->focal_length / im->pixel_width;
    p.fy = im->focal_length / im->pixel_height;
    p.cx = im->principal_x;
    p.cy = im->principal_y;
    const E57Distortion& d = im->distortion;
    if (d.present) {
      if (d.k[3] != 0 || d.k[4] != 0 || d.k[5] != 0)
        return fail(IoError::Unsupported,
                    strprintf("%s: image %d \"%s\": distortion CV_K4..CV_K6 (OpenCV's rational model) is not in the "
                              "contract's pinhole camera (k1 k2 p1 p2 k3)",
                              e57.c_str(), im->index, im->name));
      p.distortion = {d.k[0], d.k[1], d.p1, d.p2, d.k[2]};
      if (d.fx > 0 && d.fy > 0) {
        p.fx = d.fx;
        p.fy = d.fy;
        p.cx = d.cx;
        p.cy = d.cy;
      }
    }
    p.rotation = im->pose.rotation.conjugate().toRotationMatrix();
    p.center = im->pose.translation;

    std::vector<unsigned char> blob;
    if (auto s = read_e57_blob(e57.c_str(), im->image, blob); !s) return s.error();
    const fs::path partial = out / ("." + name + ".partial"), final_dir = out / name;
    fs::remove_all(partial, ec);
    fs::create_directories(partial, ec);
    if (ec) return fail(IoError::Write, strprintf("%s: cannot create: %s", partial.c_str(), ec.message().c_str()));
    EpochMeta meta;
    meta.dir = partial;
    meta.epoch = name;
    meta.time = core::iso_utc(std::int64_t(std::floor(im->time_gps >= 0 ? im->time_gps + 315964800.0 - 18.0 : mtime))).text;
    meta.station = info->scans[0].pose.translation;
    meta.image_file = partial / (im->image.png ? "image.png" : "image.jpg");
    meta.scan_file = partial / "scan.ply";
    meta.camera = geometry::Camera(geometry::PinholeCamera(p));
    {
      std::ofstream f(meta.image_file, std::ios::binary);
      f.write(reinterpret_cast<const char*>(blob.data()), static_cast<std::streamsize>(blob.size()));
      if (!f.flush()) return fail(IoError::Write, strprintf("%s: write failed", meta.image_file.c_str()));
    }
    if (auto s = write_ply(meta.scan_file, cloud); !s) return s.error();
    if (auto s = write_epoch_meta(meta); !s) return s.error();
    fs::remove_all(final_dir, ec);
    fs::rename(partial, final_dir, ec);
    if (ec) return fail(IoError::Write, strprintf("%s: cannot rename into place: %s", final_dir.c_str(), ec.message().c_str()));
    result.bundles.push_back(final_dir);
  }
  return result;
}

}  // namespace core::io
