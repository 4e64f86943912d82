#include "core/io/jobxml.hpp"

#include <charconv>
#include <cmath>

#include "core/io/mapped_file.hpp"
#include "core/io/xml_reader.hpp"

namespace core::io {

namespace fs = std::filesystem;

namespace {

enum class Rec { None, Point, Station, BackBearing, Camera, Image, Scan };

Rec record_kind(std::string_view name) {
  if (name == "PointRecord") return Rec::Point;
  if (name == "StationRecord") return Rec::Station;
  if (name == "BackBearingRecord") return Rec::BackBearing;
  if (name == "CameraRecord") return Rec::Camera;
  if (name == "ImageRecord") return Rec::Image;
  if (name == "ScanningRecord") return Rec::Scan;
  return Rec::None;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\n' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\n' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

constexpr size_t kMaxValue = 1024;  // one element's text

}  // namespace

struct JobXmlParser::Impl final : XmlHandler {
  explicit Impl(std::string source) : reader(*this, std::move(source)) {
    value.reserve(kMaxValue + 1);
    child.reserve(64);
    sub.reserve(64);
  }

  XmlReader reader;
  JobXml job;
  std::optional<core::Error<IoError>> error;
  Rec rec = Rec::None;
  std::string rec_name, rec_id;
  size_t depth = 0, rec_depth = 0;
  std::string child, sub, value;  // element under the record, under that, and its text

  void set_error(IoError code, const std::string& what) {
    if (!error) error = reader.error(code, what);
  }

  template <class V>
  bool begin(std::vector<V>& list, std::span<const XmlAttribute> attrs, Rec kind, std::string_view name) {
    if (list.size() >= JobXml::kMaxRecords) {
      set_error(IoError::CapacityExceeded, "more than " + std::to_string(JobXml::kMaxRecords) + " " + std::string(name) + "s");
      return false;
    }
    V& v = list.emplace_back();
    for (const auto& a : attrs) {
      if (a.name == "ID") v.id = a.value;
      if constexpr (requires { v.time; })
        if (a.name == "TimeStamp") v.time = a.value;
    }
    rec = kind;
    rec_name = name;
    rec_id = v.id;
    rec_depth = depth;
    return true;
  }

  bool start_element(std::string_view name, std::span<const XmlAttribute> attrs) override {
    ++depth;
    value.clear();
    if (depth == 1) {
      if (name != "JOBFile") {
        set_error(IoError::Unsupported, "root element <" + std::string(name) + "> is not <JOBFile>");
        return false;
      }
      for (const auto& a : attrs) {
        if (a.name == "jobName") job.job_name = a.value;
        if (a.name == "version") job.version = a.value;
      }
      return true;
    }
    if (rec == Rec::None) {
      switch (record_kind(name)) {
        case Rec::Point: return begin(job.points, attrs, Rec::Point, name);
        case Rec::Station: return begin(job.stations, attrs, Rec::Station, name);
        case Rec::BackBearing: return begin(job.back_bearings, attrs, Rec::BackBearing, name);
        case Rec::Camera: return begin(job.cameras, attrs, Rec::Camera, name);
        case Rec::Image: return begin(job.images, attrs, Rec::Image, name);
        case Rec::Scan: return begin(job.scans, attrs, Rec::Scan, name);
        case Rec::None: return true;
      }
    }
    if (depth == rec_depth + 1) {
      child.assign(name.substr(0, 63));
      sub.clear();
    } else if (depth == rec_depth + 2) {
      sub.assign(name.substr(0, 63));
    }
    return true;
  }

  bool text(std::string_view chars) override {
    if (rec == Rec::None) return true;
    if (value.size() + chars.size() > kMaxValue) {
      set_error(IoError::BadValue, rec_name + " " + rec_id + ": <" + child + "> longer than " + std::to_string(kMaxValue) + " bytes");
      return false;
    }
    value.append(chars);
    return true;
  }

  bool end_element(std::string_view) override {
    if (rec != Rec::None) {
      if (depth == rec_depth) rec = Rec::None;
      else if (depth == rec_depth + 1 && sub.empty()) field(child, "", trim(value));
      else if (depth == rec_depth + 2) field(child, sub, trim(value));
    }
    --depth;
    value.clear();
    return !error;
  }

  // Numbers: empty = a null value (the default stays); otherwise it must parse.
  template <class N>
  void number(std::string_view key, std::string_view v, N& out) {
    if (v.empty()) return;
    N x{};
    const char* first = v.data() + (v.front() == '+' ? 1 : 0);
    const auto r = std::from_chars(first, v.data() + v.size(), x);
    bool finite = true;
    if constexpr (std::is_floating_point_v<N>) finite = std::isfinite(x);
    if (r.ec != std::errc() || r.ptr != v.data() + v.size() || !finite) {
      set_error(IoError::BadValue, rec_name + " " + rec_id + ": <" + std::string(key) + "> '" + std::string(v.substr(0, 40)) +
                                       "' is not a number");
      return;
    }
    out = x;
  }
  void number(std::string_view key, std::string_view v, std::optional<double>& out) {
    double x = NAN;
    number(key, v, x);
    if (std::isfinite(x)) out = x;
  }

  void field(std::string_view key, std::string_view sub_key, std::string_view v) {
    switch (rec) {
      case Rec::Point: {
        auto& p = job.points.back();
        if (sub_key.empty()) {
          if (key == "Name") p.name = v;
          else if (key == "Deleted") p.deleted = v == "true";
        } else if (key == "Grid") {
          if (sub_key == "North") number(sub_key, v, p.north);
          else if (sub_key == "East") number(sub_key, v, p.east);
          else if (sub_key == "Elevation") number(sub_key, v, p.elevation);
        }
        return;
      }
      case Rec::Station: {
        auto& s = job.stations.back();
        if (key == "StationName") s.name = v;
        else if (key == "TheodoliteHeight") number(key, v, s.theodolite_height);
        return;
      }
      case Rec::BackBearing: {
        auto& b = job.back_bearings.back();
        if (key == "StationRecordID") b.station_id = v;
        else if (key == "OrientationCorrection") number(key, v, b.orientation_correction_deg);
        return;
      }
      case Rec::Camera: {
        auto& c = job.cameras.back();
        if (key == "X0") number(key, v, c.x0);
        else if (key == "Y0") number(key, v, c.y0);
        else if (key == "CK") number(key, v, c.ck);
        else if (key == "S0") number(key, v, c.s0);
        else if (key == "C0") number(key, v, c.c0_deg);
        else if (key == "Z0") number(key, v, c.z0_deg);
        else if (key == "PixelSizeX") number(key, v, c.pixel_size_x);
        else if (key == "PixelSizeY") number(key, v, c.pixel_size_y);
        else if (key == "PixelCountX") number(key, v, c.pixel_count_x);
        else if (key == "PixelCountY") number(key, v, c.pixel_count_y);
        return;
      }
      case Rec::Image: {
        auto& i = job.images.back();
        if (key == "StationID") i.station_id = v;
        else if (key == "BackBearingID") i.back_bearing_id = v;
        else if (key == "CameraID") i.camera_id = v;
        else if (key == "FileName") i.file = v;
        else if (key == "HorizontalAngle") number(key, v, i.hz_deg);
        else if (key == "VerticalAngle") number(key, v, i.v_deg);
        else if (key == "Width") number(key, v, i.width);
        else if (key == "Height") number(key, v, i.height);
        else if (key == "SourceX") number(key, v, i.source_x);
        else if (key == "SourceY") number(key, v, i.source_y);
        else if (key == "SourceWidth") number(key, v, i.source_width);
        else if (key == "SourceHeight") number(key, v, i.source_height);
        return;
      }
      case Rec::Scan: {
        auto& s = job.scans.back();
        if (key == "StationID") s.station_id = v;
        else if (key == "Type") s.type = v;
        else if (key == "FileName") s.file = v;
        else if (key == "NumberOfPoints") number(key, v, s.points);
        else if (key == "HorizontalStep") number(key, v, s.hz_step_deg);
        else if (key == "VerticalStep") number(key, v, s.v_step_deg);
        return;
      }
      case Rec::None: return;
    }
  }
};

JobXmlParser::JobXmlParser(std::string source) : impl_(std::make_unique<Impl>(std::move(source))) {}
JobXmlParser::~JobXmlParser() = default;

IoStatus JobXmlParser::feed(std::string_view bytes) {
  auto st = impl_->reader.feed(bytes);
  if (impl_->error) return *impl_->error;  // the handler's error stopped the reader
  return st;
}

IoResult<JobXml> JobXmlParser::finish() {
  if (impl_->error) return *impl_->error;
  if (auto st = impl_->reader.finish(); !st) return st.error();
  return std::move(impl_->job);
}

IoResult<JobXml> read_jobxml(const fs::path& file) {
  constexpr std::uintmax_t kMaxBytes = 64ull << 20;
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  if (ec) return core::fail(IoError::NotFound, file.string() + ": " + ec.message());
  if (size > kMaxBytes) return core::fail(IoError::CapacityExceeded, file.string() + ": larger than 64 MiB");
  MappedFile mapped;
  if (auto st = mapped.open(file); !st) return st.error();
  JobXmlParser parser(file.string());
  if (auto st = parser.feed(mapped.text()); !st) return st.error();
  return parser.finish();
}

namespace {

constexpr double kDeg = M_PI / 180.0;

template <class V>
const V* find_id(const std::vector<V>& list, const std::string& id) {
  for (const auto& v : list)
    if (v.id == id) return &v;
  return nullptr;
}

// A file named by the job, inside dir: '\' separators allowed, no absolute path, no "..".
IoResult<fs::path> job_file(const fs::path& dir, std::string name, const std::string& what) {
  for (auto& c : name)
    if (c == '\\') c = '/';
  const fs::path rel = fs::path(name).lexically_normal();
  if (name.empty() || rel.is_absolute() || rel.empty() || *rel.begin() == "..")
    return core::fail(IoError::BadValue, dir.string() + ": " + what + " FileName '" + name + "' is not a file inside the export");
  const fs::path p = dir / rel;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return core::fail(IoError::NotFound, p.string() + ": " + what + " file does not exist");
  return p;
}

}  // namespace

IoResult<EpochMeta> jobxml_epoch_meta(const JobXml& job, const fs::path& dir) {
  const std::string where = dir.string() + ": JobXML job '" + job.job_name + "'";
  auto missing = [&](const std::string& what) { return core::fail(IoError::MissingKey, where + ": " + what); };
  if (job.images.empty()) return missing("no ImageRecord (" + std::to_string(job.stations.size()) + " StationRecord, " +
                                         std::to_string(job.points.size()) + " PointRecord)");
  const JobImage& img = job.images.back();
  const JobCamera* cam = find_id(job.cameras, img.camera_id);
  if (!cam) return missing("CameraRecord '" + img.camera_id + "' of ImageRecord " + img.id);
  const JobStation* st = find_id(job.stations, img.station_id);
  if (!st) return missing("StationRecord '" + img.station_id + "' of ImageRecord " + img.id);
  const JobPoint* pt = nullptr;
  for (const auto& p : job.points)
    if (p.name == st->name && !p.deleted && p.north && p.east && p.elevation) pt = &p;
  if (!pt) return missing("PointRecord '" + st->name + "' with Grid coordinates (the station of StationRecord " + st->id + ")");
  const JobScan* scan = nullptr;
  for (const auto& s : job.scans)
    if (s.station_id == img.station_id) scan = &s;
  if (!scan) return missing("no ScanningRecord from StationRecord " + st->id + " (the station of ImageRecord " + img.id + ")");

  auto bad = [&](const std::string& what) { return core::fail(IoError::BadValue, where + ": " + what); };
  if (img.width <= 0 || img.height <= 0) return bad("ImageRecord " + img.id + ": Width and Height must be > 0");
  if (!(cam->ck > 0) || !(cam->pixel_size_x > 0) || !(cam->pixel_size_y > 0))
    return bad("CameraRecord " + cam->id + ": CK, PixelSizeX and PixelSizeY must be > 0");
  if (std::fabs(cam->pixel_size_x - cam->pixel_size_y) > 1e-3 * cam->pixel_size_x)
    return core::fail(IoError::Unsupported, where + ": CameraRecord " + cam->id + ": pixels are not square");

  // Sensor pixels -> image pixels (the image may be a crop and/or a binned copy).
  const double sensor_w = cam->pixel_count_x > 0 ? cam->pixel_count_x : img.width;
  const double sensor_h = cam->pixel_count_y > 0 ? cam->pixel_count_y : img.height;
  const double src_w = img.source_width > 0 ? img.source_width : sensor_w;
  const double src_h = img.source_height > 0 ? img.source_height : sensor_h;
  const double scale_x = src_w / img.width, scale_y = src_h / img.height;
  if (std::fabs(scale_x - scale_y) > 1e-3 * scale_x)
    return core::fail(IoError::Unsupported, where + ": ImageRecord " + img.id + ": scaled differently in x and y");
  const double cx_sensor = (sensor_w - 1) / 2 + cam->x0 / cam->pixel_size_x;
  const double cy_sensor = (sensor_h - 1) / 2 + cam->y0 / cam->pixel_size_y;

  geometry::PixelAngleParams p;
  p.width = img.width;
  p.height = img.height;
  p.cx = (cx_sensor + 0.5 - img.source_x) / scale_x - 0.5;
  p.cy = (cy_sensor + 0.5 - img.source_y) / scale_y - 0.5;
  p.pixel_angle = std::atan(cam->pixel_size_x / cam->ck) * scale_x;
  double hz_deg = img.hz_deg;
  if (const JobBackBearing* bb = find_id(job.back_bearings, img.back_bearing_id)) hz_deg += bb->orientation_correction_deg;
  hz_deg = std::fmod(hz_deg, 360.0);
  if (hz_deg < 0) hz_deg += 360.0;
  p.principal_hz = hz_deg * kDeg;
  p.principal_v = img.v_deg * kDeg;

  EpochMeta meta;
  meta.dir = dir;
  meta.epoch = dir.filename().string();
  meta.time = img.time;
  meta.station = geometry::Vec3(*pt->east, *pt->north, *pt->elevation + st->theodolite_height);
  p.center = geometry::camera_center_from_offset(meta.station, p.principal_hz, p.principal_v, cam->s0,
                                                 cam->c0_deg * kDeg, cam->z0_deg * kDeg);
  meta.camera = geometry::PixelAngleCamera(p);
  auto image = job_file(dir, img.file, "ImageRecord " + img.id);
  if (!image) return image.error();
  auto cloud = job_file(dir, scan->file, "ScanningRecord " + scan->id);
  if (!cloud) return cloud.error();
  meta.image_file = *image;
  meta.scan_file = *cloud;
  return meta;
}

}  // namespace core::io
