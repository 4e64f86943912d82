#include "hal/sim/simulator.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>

#include "core/common/iso_time.hpp"
#include "core/common/strings.hpp"
#include "core/io/epoch_bundle.hpp"
#include "core/io/json.hpp"
#include "core/io/json_writer.hpp"
#include "hal/sim/sim_camera.hpp"
#include "hal/sim/texture_synth.hpp"

namespace hal::sim {

namespace fs = std::filesystem;
using core::fail;
using core::strprintf;
using core::geometry::Vec3;

namespace {

constexpr std::int64_t kFirstEpochTime = 1780300800;  // 2026-06-01T08:00:00Z; one epoch per hour

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Re-emits a parsed JSON value (numbers keep their exact value: shortest round trip).
void emit(core::io::JsonWriter& w, const core::io::JsonValue& v) {
  using T = core::io::JsonValue::Type;
  switch (v.type()) {
    case T::Null: w.null(); break;
    case T::Bool: w.value(v.as_bool()); break;
    case T::Number: w.value(v.as_number()); break;
    case T::String: w.value(v.as_string()); break;
    case T::Array: {
      bool flat = true;
      for (size_t i = 0; i < v.size(); ++i) flat = flat && v[i].is_number();
      w.begin_array(flat);
      for (size_t i = 0; i < v.size(); ++i) emit(w, v[i]);
      w.end_array();
      break;
    }
    case T::Object:
      w.begin_object();
      for (size_t i = 0; i < v.size(); ++i) emit(w.key(v.key(i)), v[i]);
      w.end_object();
      break;
  }
}

// Rewrites epoch.json's camera in the telescope-angles + offset form of eq. (1)-(2): the
// same centre for a reader (it recomputes camera_center_from_offset from the same numbers).
core::Status<SimError> rewrite_offset_form(const fs::path& file, const SimConfig& c, const Pointing& pt) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  auto root = core::io::JsonParser().parse(text.str(), file.string());
  if (!root) return fail(SimError::Write, root.message());
  core::io::JsonWriter w;
  w.begin_object();
  for (size_t i = 0; i < root->size(); ++i) {
    const auto& v = (*root)[i];
    w.key(root->key(i));
    if (root->key(i) != "camera") {
      emit(w, v);
      continue;
    }
    w.begin_object();
    for (size_t k = 0; k < v.size(); ++k)
      if (v.key(k) != "center") emit(w.key(v.key(k)), v[k]);
    w.key("telescope_hz_deg").value(pt.hz_deg).key("telescope_v_deg").value(pt.v_deg);
    w.key("offset").begin_object(true);
    w.key("d3d_m").value(c.camera_offset_m).key("hz_diff_deg").value(c.camera_offset_hz_deg);
    w.key("v_diff_deg").value(c.camera_offset_v_deg).end_object();
    w.end_object();
  }
  w.end_object();
  if (auto s = w.save(file); !s) return fail(SimError::Write, s.message());
  return {};
}

}  // namespace

core::Status<SimError> Simulator::validate(const SimConfig& c) {
  auto bad = [](const std::string& m) { return fail(SimError::BadConfig, m); };
  if (c.width < 16 || c.height < 16 || c.width > 20000 || c.height > 20000)
    return bad(strprintf("image size %dx%d out of range (16..20000)", c.width, c.height));
  if (!(c.pixel_angle_arcsec > 0) || c.pixel_angle_arcsec * std::max(c.width, c.height) > 60 * 3600.0)
    return bad(strprintf("pixel angle %g\" must be > 0 with a field of view under 60 deg", c.pixel_angle_arcsec));
  if (!c.origin.allFinite()) return bad("--origin must be finite");
  if (!(c.distance >= 1.0 && c.distance <= 200.0)) return bad(strprintf("distance %g m out of range (1..200)", c.distance));
  const auto& g = c.beam;
  if (!(g.span > 0 && g.overhang >= 0 && g.height > 0 && g.depth > 0)) return bad("beam dimensions must be positive");
  if (!(std::abs(c.camera_offset_m) < 0.5 * g.height))
    return bad("camera offset must be smaller than half the beam height (the station must see only the front face)");
  if (c.loads_mm.empty()) return bad("--loads: at least one load (the reference epoch)");
  for (double d : c.loads_mm)
    if (!std::isfinite(d) || std::abs(d) * 1e-3 > g.span / 20)
      return bad(strprintf("--loads: deflection %g mm out of range (|delta| <= span/20)", d));
  if (c.supersample < 1 || c.supersample > 8) return bad(strprintf("supersampling %d out of range (1..8)", c.supersample));
  if (c.threads < 1 || c.threads > 64) return bad(strprintf("--threads %d out of range (1..64)", c.threads));
  if (c.scan_points < 100 || c.scan_points > 20000000) return bad(strprintf("--scan-points %ld out of range (100..2e7)", c.scan_points));
  if (!(c.range_sigma_mm >= 0 && c.range_sigma_mm < 100)) return bad(strprintf("--range-sigma-mm %g out of range", c.range_sigma_mm));
  if (!(c.pointing_deg >= 0 && c.pointing_deg <= 5)) return bad(strprintf("pointing error %g deg out of range (0..5)", c.pointing_deg));
  if (!(std::abs(c.zoom_change) < 0.2)) return bad(strprintf("zoom change %g out of range (-0.2..0.2)", c.zoom_change));
  if (!(std::abs(c.calib_dcx_px) <= 50 && std::abs(c.calib_dcy_px) <= 50 && std::abs(c.calib_radial_px) <= 50))
    return bad("calibration residual beyond 50 px");
  if (!(c.shadow_factor > 0 && c.shadow_factor <= 1 && c.shadow_penumbra_m > 0))
    return bad("shadow factor must be in (0, 1] and its penumbra > 0");
  if (c.jpeg_quality < 1 || c.jpeg_quality > 100) return bad(strprintf("JPEG quality %d out of range (1..100)", c.jpeg_quality));
  return {};
}

Simulator::Simulator(const SimConfig& c)
    : cfg_(c),
      camera_(make_camera(c)),
      camera_local_(camera_.center() - c.origin),
      residual_(c),
      scene_(c, camera_local_),
      renderer_(c.supersample, c.threads),
      noise_(c),
      scanner_(c, camera_, scene_),
      radiance_(c.height, c.width, CV_32F),
      work_(c.height, c.width, CV_32F),
      image_(c.height, c.width, CV_8U),
      cloud_(scanner_.grid().size()) {}

BeamTruth Simulator::truth() const {
  std::vector<double> deltas;
  for (double d : cfg_.loads_mm) deltas.push_back(d * 1e-3);
  return BeamTruth(cfg_.beam, cfg_.origin + scene_.beam_centre(), std::move(deltas));
}

Pointing Simulator::pointing(int serial) const {
  Pointing p;
  p.hz_deg += cfg_.pointing_hz_deg;  // a fixed pointing of every epoch (SimConfig)
  p.v_deg += cfg_.pointing_v_deg;
  if (cfg_.pointing_deg > 0) {
    std::mt19937_64 rng((cfg_.seed * 1000003ull + uint64_t(serial)) * 0xD6E8FEB86659FD93ull + 19);
    const double t = std::uniform_real_distribution<double>(0, 2 * core::geometry::kPi)(rng);
    p.hz_deg += cfg_.pointing_deg * std::cos(t);
    p.v_deg += cfg_.pointing_deg * std::sin(t);
  }
  if (serial > 0) p.zoom = 1 + cfg_.zoom_change;
  return p;
}

SceneTruth Simulator::scene_truth() const {
  std::array<Eigen::AlignedBox3d, 2> sup;
  for (int i = 0; i < 2; ++i)
    sup[size_t(i)] = Eigen::AlignedBox3d(cfg_.origin + scene_.support(i).min(), cfg_.origin + scene_.support(i).max());
  std::vector<bool> occluded;
  if (cfg_.occluder_epoch >= 0) {
    occluded.assign(size_t(cfg_.occluder_epoch) + 1, false);
    occluded.back() = true;
  }
  const Eigen::AlignedBox3d occ(cfg_.origin + scene_.occluder_box().min(), cfg_.origin + scene_.occluder_box().max());
  return SceneTruth(truth(), sup, cfg_.origin.y() + scene_.wall_y(), occ, std::move(occluded), residual_);
}

core::Result<EpochReport, SimError> Simulator::write_epoch(int index, const fs::path& dir) {
  EpochReport rep;
  // every epoch written gets its own noise, pointing, shadow and time stamp, even when the
  // load repeats (the appliance's cycle repeats the loads)
  const int serial = written_++;
  rep.serial = serial;
  rep.delta_mm = cfg_.loads_mm[size_t(index)];
  scene_.set_delta(rep.delta_mm * 1e-3);
  const uint64_t seed = cfg_.seed * 1000003ull + uint64_t(serial);
  rep.pointing = pointing(serial);
  const core::geometry::Camera camera = make_camera(cfg_, rep.pointing);
  const Vec3 camera_local = camera.center() - cfg_.origin;
  rep.occluded = cfg_.occluder_epoch >= 0 && serial == cfg_.occluder_epoch;
  scene_.set_occluder(rep.occluded);
  if (cfg_.shadow) scene_.set_shadow(scene_.random_shadow(cfg_, seed));
  rep.shadow = scene_.shadow();

  auto t0 = std::chrono::steady_clock::now();
  renderer_.render(camera, camera_local, scene_, radiance_, residual_);
  rep.render_s = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  radiance_.copyTo(work_);
  rep.illumination = noise_.apply(work_, seed, image_);
  rep.imaging_s = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  rep.scan = scanner_.scan(scene_, seed, cloud_);
  rep.scan_s = seconds_since(t0);

  std::mt19937_64 rng(seed * 0x94D049BB133111EBull + 1);
  rep.lvdt_mm = rep.delta_mm + cfg_.lvdt_sigma_mm * std::normal_distribution<double>(0, 1)(rng);

  t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return fail(SimError::Write, strprintf("%s: cannot create directory: %s", dir.c_str(), ec.message().c_str()));
  const fs::path image_file = dir / (cfg_.jpeg ? "image.jpg" : "image.png");
  try {
    std::vector<int> params;
    if (cfg_.jpeg) params = {cv::IMWRITE_JPEG_QUALITY, cfg_.jpeg_quality};
    if (!cv::imwrite(image_file.string(), image_, params))
      return fail(SimError::Write, strprintf("%s: cannot write image", image_file.c_str()));
  } catch (const cv::Exception& e) {
    return fail(SimError::Write, strprintf("%s: %s", image_file.c_str(), e.what()));
  }
  const fs::path scan_file = dir / "scan.ply";
  if (auto s = core::io::write_ply(scan_file, cloud_); !s) return fail(SimError::Write, s.message());

  core::io::EpochMeta meta;
  meta.dir = dir;
  meta.epoch = strprintf("%02d", serial);
  meta.time = core::iso_utc(kFirstEpochTime + 3600 * std::int64_t(serial)).text;
  meta.station = cfg_.origin;
  meta.image_file = image_file;
  meta.scan_file = scan_file;
  meta.range_sigma_mm = cfg_.range_sigma_mm;
  meta.camera = camera;
  const auto& g = cfg_.beam;
  const Vec3 lvdt = cfg_.origin + scene_.beam_centre() + Vec3(0, 0.5 * g.depth, -0.5 * g.height);
  meta.sensors.push_back({"LVDT1", "lvdt", lvdt, Vec3(0, 0, -1), rep.lvdt_mm});
  if (auto s = core::io::write_epoch_meta(meta); !s) return fail(SimError::Write, s.message());
  if (cfg_.camera_offset_form)
    if (auto s = rewrite_offset_form(dir / "epoch.json", cfg_, rep.pointing); !s) return s.error();
  rep.write_s = seconds_since(t0);
  return rep;
}

core::Status<SimError> Simulator::write_truth(const fs::path& file, const std::vector<EpochReport>& reports) const {
  core::io::JsonWriter w;
  w.begin_object();
  w.key("format").value("rgbdmon-sim-truth/1");
  w.key("seed").value(int64_t(cfg_.seed));
  w.key("station").begin_array(true).value(cfg_.origin.x()).value(cfg_.origin.y()).value(cfg_.origin.z()).end_array();
  const Vec3 cc = camera_.center();
  w.key("camera_center").begin_array(true).value(cc.x()).value(cc.y()).value(cc.z()).end_array();
  truth().write_json(w);
  w.key("targets").begin_object();
  w.key("radius_m").value(kTargetRadius).key("ring_radius_m").value(kTargetRingRadius);
  w.key("material_xz").begin_array();
  for (const auto& p : beam_targets(cfg_.beam)) w.begin_array(true).value(p.x()).value(p.y()).end_array();
  w.end_array().end_object();
  w.key("supports").begin_array();
  for (int i = 0; i < 2; ++i) {
    const auto& b = scene_.support(i);
    const Vec3 lo = cfg_.origin + b.min(), hi = cfg_.origin + b.max();
    w.begin_object(true);
    w.key("min").begin_array(true).value(lo.x()).value(lo.y()).value(lo.z()).end_array();
    w.key("max").begin_array(true).value(hi.x()).value(hi.y()).value(hi.z()).end_array();
    w.end_object();
  }
  w.end_array();
  w.key("wall_y").value(cfg_.origin.y() + scene_.wall_y());
  if (cfg_.occluder_epoch >= 0) {
    const auto& b = scene_.occluder_box();
    const Vec3 lo = cfg_.origin + b.min(), hi = cfg_.origin + b.max();
    w.key("occluder").begin_object(true);
    w.key("min").begin_array(true).value(lo.x()).value(lo.y()).value(lo.z()).end_array();
    w.key("max").begin_array(true).value(hi.x()).value(hi.y()).value(hi.z()).end_array();
    w.key("epoch").value(cfg_.occluder_epoch);
    w.end_object();
  }
  w.key("calibration_residual").begin_object(true);
  w.key("dcx_px").value(residual_.dcx()).key("dcy_px").value(residual_.dcy()).key("radial_px").value(residual_.radial());
  w.key("width").value(cfg_.width).key("height").value(cfg_.height);
  w.end_object();
  w.key("scan").begin_object(true);
  w.key("step_deg").value(core::geometry::rad2deg(scanner_.grid().step));
  w.key("n_hz").value(scanner_.grid().n_hz).key("n_v").value(scanner_.grid().n_v);
  w.key("footprint_m").value(cfg_.footprint_m).key("footprint_range_m").value(cfg_.footprint_range_m);
  w.end_object();
  w.key("epochs").begin_array();
  for (size_t i = 0; i < reports.size(); ++i) {
    const auto& r = reports[i];
    w.begin_object();
    w.key("dir").value(strprintf("epoch-%02zu", i)).key("delta_mm").value(r.delta_mm);
    w.key("lvdt_reading_mm").value(r.lvdt_mm);
    w.key("illumination").begin_object(true);
    w.key("gain").value(r.illumination.gain).key("offset_dn").value(r.illumination.offset_dn);
    w.key("gradient_u").value(r.illumination.gradient_u).key("gradient_v").value(r.illumination.gradient_v);
    w.end_object();
    w.key("scan_points").value(r.scan.points).key("mixed_returns").value(r.scan.mixed);
    w.key("telescope").begin_object(true);
    w.key("hz_deg").value(r.pointing.hz_deg).key("v_deg").value(r.pointing.v_deg).key("zoom").value(r.pointing.zoom);
    w.end_object();
    w.key("occluder").value(r.occluded);
    if (r.shadow.on) {
      w.key("shadow").begin_object(true);
      w.key("edge_h").value(cfg_.origin.z() + r.shadow.edge_h).key("edge_slope").value(r.shadow.edge_slope);
      w.key("factor").value(r.shadow.factor);
      w.end_object();
    }
    w.end_object();
  }
  w.end_array();
  w.end_object();
  if (auto s = w.save(file); !s) return fail(SimError::Write, s.message());
  return {};
}

core::Status<SimError> Simulator::run(const fs::path& out, std::vector<EpochReport>& reports) {
  reports.clear();
  for (size_t i = 0; i < cfg_.loads_mm.size(); ++i) {
    auto r = write_epoch(int(i), out / strprintf("epoch-%02zu", i));
    if (!r) return r.error();
    reports.push_back(*r);
  }
  return write_truth(out / "truth.json", reports);
}

}  // namespace hal::sim
