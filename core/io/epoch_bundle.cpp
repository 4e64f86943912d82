#include "core/io/epoch_bundle.hpp"

#include <algorithm>
#include <system_error>

#include "core/io/epoch_meta_reader.hpp"
#include "core/io/json_writer.hpp"

namespace core::io {

namespace fs = std::filesystem;
using geometry::Vec3;

IoResult<EpochMeta> read_epoch_meta(const fs::path& dir) {
  EpochMetaReader reader;
  EpochMeta m;
  if (auto st = reader.read(dir.native(), m); !st) return st.error();
  m.dir = dir;
  m.image_file = reader.image_file().c_str();
  m.scan_file = reader.scan_file().c_str();
  return m;
}

namespace {

void write_vec3(JsonWriter& w, std::string_view key, const Vec3& v) {
  w.key(key).begin_array(true).value(v.x()).value(v.y()).value(v.z()).end_array();
}

// EpochMeta holds file names resolved against the bundle directory (dir / name): those are
// written back relative to dir. A relative name that does not start with dir is taken as
// already relative to the bundle and written as given; a file outside the bundle, absolute.
std::string relative_name(const fs::path& file, const fs::path& dir) {
  const auto norm = [](const fs::path& p) { return fs::absolute(p).lexically_normal(); };
  const bool under_dir = std::mismatch(dir.begin(), dir.end(), file.begin(), file.end()).first == dir.end();
  if (file.is_relative() && !under_dir) return file.string();
  const fs::path rel = norm(file).lexically_relative(norm(dir));
  if (rel.empty() || *rel.begin() == "..") return norm(file).string();
  return rel.string();
}

void write_camera(JsonWriter& w, const geometry::Camera& camera) {
  w.key("camera").begin_object();
  w.key("model").value(camera.model_name());
  w.key("width").value(camera.width());
  w.key("height").value(camera.height());
  if (const auto* pin = std::get_if<geometry::PinholeCamera>(&camera.model())) {
    const geometry::PinholeParams& p = pin->params();
    w.key("fx").value(p.fx).key("fy").value(p.fy).key("cx").value(p.cx).key("cy").value(p.cy);
    w.key("distortion").begin_array(true);
    for (double k : p.distortion) w.value(k);
    w.end_array();
    w.key("rotation").begin_array();
    for (int r = 0; r < 3; ++r) {
      w.begin_array(true);
      for (int c = 0; c < 3; ++c) w.value(p.rotation(r, c));
      w.end_array();
    }
    w.end_array();
  } else {
    const auto& p = std::get<geometry::PixelAngleCamera>(camera.model()).params();
    w.key("cx").value(p.cx).key("cy").value(p.cy);
    w.key("pixel_angle_arcsec").value(geometry::rad2arcsec(p.pixel_angle));
    w.key("principal_hz_deg").value(geometry::rad2deg(p.principal_hz));
    w.key("principal_v_deg").value(geometry::rad2deg(p.principal_v));
  }
  write_vec3(w, "center", camera.center());
  w.end_object();
}

}  // namespace

IoStatus write_epoch_meta(const EpochMeta& meta) {
  JsonWriter w;
  w.begin_object();
  w.key("format").value(kEpochFormat);
  w.key("epoch").value(meta.epoch);
  w.key("time").value(meta.time);
  w.key("station").begin_object(true);
  w.key("x").value(meta.station.x()).key("y").value(meta.station.y());
  w.key("h").value(meta.station.z()).end_object();
  w.key("image").begin_object(true).key("file").value(relative_name(meta.image_file, meta.dir));
  w.end_object();
  w.key("scan").begin_object(true).key("file").value(relative_name(meta.scan_file, meta.dir));
  if (meta.range_sigma_mm) w.key("range_sigma_mm").value(*meta.range_sigma_mm);
  w.end_object();
  write_camera(w, meta.camera);
  w.key("sensors").begin_array();
  for (const SensorReading& s : meta.sensors) {
    w.begin_object();
    w.key("id").value(s.id).key("kind").value(s.kind);
    if (s.position) write_vec3(w, "position", *s.position);
    write_vec3(w, "axis", s.axis);
    w.key("reading_mm");
    if (s.reading_mm)
      w.value(*s.reading_mm);
    else
      w.null();
    w.end_object();
  }
  w.end_array();
  w.end_object();
  std::error_code ec;
  fs::create_directories(meta.dir, ec);
  return w.save(meta.dir / "epoch.json");
}

}  // namespace core::io
