#include "firmware/cycle/epoch_cycle.hpp"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <utility>

#include "core/common/directory.hpp"
#include "core/common/strings.hpp"

#include "core/io/image_file.hpp"
#include "core/report/displacement_table.hpp"
#include "core/report/dh_map.hpp"
#include "core/report/thumbnail.hpp"
#include "core/wire/geometry_codec.hpp"

namespace firmware::cycle {

namespace fs = std::filesystem;
using console::ControlError;
using core::fail;

namespace {

constexpr int kThumbnailWidth = 640;          // the office map's reference picture
constexpr size_t kThumbnailBytes = 30000;     // its JPEG at most (UplinkConfig::max_thumbnail_bytes)
using LvdtResult = core::Result<hal::lvdt::Displacement, hal::lvdt::SensorError>;

// A deadline `limit` after `start` on the step clock (none for a limit of 0).
core::Deadline step_deadline(const hal::clock::Clock& clock, hal::clock::TimePoint start,
                             std::chrono::milliseconds limit) {
  if (limit.count() <= 0) return {};
  const auto now = [](const void* c) { return static_cast<const hal::clock::Clock*>(c)->now().time_since_epoch(); };
  return core::Deadline::at(start.time_since_epoch() + limit, limit, now, &clock);
}

ControlError from_instrument(hal::instrument::InstrumentError e) {
  using hal::instrument::InstrumentError;
  switch (e) {
    case InstrumentError::Timeout:
    case InstrumentError::Disconnected: return ControlError::Timeout;
    default: return ControlError::Device;
  }
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// Every LVDT channel's reading with the sensors powered once for them: sensor_power on,
// the warm-up, each channel's reading handed to each(i, result) (power_down() switches it
// off again; a board without the line reads at once). A failed power-on is every
// channel's error.
template <class F>
void read_powered(const CycleDevices& d, std::chrono::milliseconds warmup, F&& each) {
  if (d.sensor_power) {
    if (auto st = d.sensor_power->set(true); !st) {
      for (size_t i = 0; i < d.lvdt_count; ++i)
        each(i, LvdtResult(fail(hal::lvdt::SensorError::Io, "sensor_power: " + st.message())));
      return;
    }
    d.step_clock->sleep_for(warmup);
  }
  for (size_t i = 0; i < d.lvdt_count; ++i) each(i, d.lvdt[i].sensor->read());
  if (d.sensor_power) (void)d.sensor_power->set(false);  // a failure shows at power down
}

}  // namespace

EpochCycle::EpochCycle(const core::config::Config& config, CycleDevices devices, storage::Storage& db,
                       storage::RawRing& ring, const fs::path& data_dir, CycleSettings timeouts)
    : config_(config), dev_(std::move(devices)), db_(db), ring_(ring), data_dir_(data_dir), t_(timeouts) {}

EpochCycle::~EpochCycle() = default;

core::Status<CycleError> EpochCycle::start() {
  if (!dev_.instrument || !dev_.instrument_power || !dev_.importer || !dev_.schedule_clock || !dev_.step_clock)
    return fail(CycleError::Config, "epoch cycle: instrument, instrument_power, importer and clocks are required");
  const auto& cap = config_.capacities;
  if (cap.image_width < 1 || cap.image_height < 1 || cap.scan_points < 1 || cap.features < 1)
    return fail(CycleError::Config, "epoch cycle: [capacities] must all be positive");
  proc_cfg_.capacities.max_width = int(cap.image_width);
  proc_cfg_.capacities.max_height = int(cap.image_height);
  proc_cfg_.capacities.max_points = size_t(cap.scan_points);
  proc_cfg_.matcher.max_features = int(cap.features);
  proc_cfg_.matcher.threads = 2;
  proc_cfg_.alpha = config_.alarm_significance;
  processor_ = std::make_unique<core::pipeline::EpochProcessor>(proc_cfg_);
  processor_->reserve(result_);
  grey_.create(int(cap.image_height), int(cap.image_width), CV_8U);
  if (dev_.instrument->capabilities().image_download) {
    download_.reserve(cap.image_width, cap.image_height);
    meta_reader_.require_image(false);  // the export's image file is the downloaded one
  }
  cloud_ = core::io::PointCloud(size_t(cap.scan_points));
  rows_.reserve(size_t(cap.features));
  wire_points_.reserve(size_t(cap.features));
  ref_features_.reserve(size_t(cap.features));
  wire_geometry_.reserve(size_t(cap.features));
  thumbnail_.reserve(kThumbnailBytes);
  wire_summary_.appliance_id = config_.appliance_id;
  wire_summary_.software_version = "rgbdmon";
  meta_.sensors.reserve(8);
  event_.time.reserve(32);
  event_.message.reserve(512);
  station_.points.reserve(config_.control_points.size());
  last_.record.time.reserve(32);
  last_.record.status.reserve(16);
  next_due_ = dev_.schedule_clock->now();

  // Raw files of the newest epochs without a row: a power cut came between their raw
  // writes and their commit (persist writes them inside the transaction).
  while (ring_.newest() > 0) {
    auto e = db_.epoch(ring_.newest());
    if (e || e.code() != storage::StorageError::NotFound) break;
    if (auto st = ring_.remove(ring_.newest()); !st) return fail(CycleError::Storage, st.message());
  }
  auto ref = db_.reference();
  if (!ref) return fail(CycleError::Storage, ref.message());
  std::int64_t id = *ref;
  if (id == 0 && config_.reference_epoch > 0) id = config_.reference_epoch;
  if (id > 0) {
    if (auto st = load_reference(id); !st) return fail(CycleError::Reference, st.message());
    if (auto st = submit_geometry(false); !st) record_event("error", "reference: geometry: " + st.message());
    if (*ref == 0)
      if (auto st = db_.set_reference(id); !st) return fail(CycleError::Reference, st.message());
  }
  if (auto n = db_.epoch_count()) epochs_run_ = *n;
  std::vector<storage::EpochRecord> newest;
  newest.reserve(1);
  if (db_.recent_epochs(1, newest) && !newest.empty()) last_epoch_time_ = newest[0].time;
  return {};
}

void EpochCycle::iso_time(std::string& out) const {
  const auto since = std::chrono::duration_cast<std::chrono::seconds>(dev_.schedule_clock->now().time_since_epoch());
  const std::time_t t = std::time_t(time_base_s_ + since.count());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  out = buf;
}

void EpochCycle::record_event(const char* level, std::string_view message) {
  storage::EventRecord& e = event_;
  iso_time(e.time);
  e.level = level;
  e.source = "cycle";
  e.message.assign(message);
  if (auto st = db_.add_event(e); !st) std::fprintf(stderr, "rgbdmon run: event not stored: %s\n", st.message().c_str());
}

EpochCycle::Step EpochCycle::enter(CycleState s) {
  if (between_steps_) between_steps_();
  if (dev_.watchdog)
    if (auto st = dev_.watchdog->kick(); !st) record_event("warn", "watchdog: " + st.message());
  state_ = s;
  step_start_ = dev_.step_clock->now();  // the steps' limits count from here
  if (trace_) trace_(to_string(s));
  Step st = run_step(s);
  const auto limit = t_.limit(s);  // a step that is not cut short is checked afterwards
  if (st && limit.count() > 0 && dev_.step_clock->now() - step_start_ > limit)
    return fail(ControlError::Timeout, "took longer than " + std::to_string(limit.count()) + " ms");
  return st;
}

EpochCycle::Step EpochCycle::run_step(CycleState s) {
  switch (s) {
    case CycleState::Wake: return wake();
    case CycleState::PowerOn: return power_on();
    case CycleState::WaitInstrument: return wait_instrument();
    case CycleState::StationCheck: return station_check();
    case CycleState::Acquire: return acquire();
    case CycleState::ReadLvdt: return read_sensor();
    case CycleState::Process: return process();
    case CycleState::EvaluateAlarm: return evaluate_alarm();
    case CycleState::Persist: return persist();
    case CycleState::Queue: return queue();
    case CycleState::PowerDown: return power_down();
    case CycleState::Sleeping: return {};
  }
  return {};
}

const StoredEpoch& EpochCycle::run_epoch_now() {
  {  // a fresh summary whose strings keep their buffers (reserved in start())
    auto& r = last_.record;
    std::string time = std::move(r.time), status = std::move(r.status), reason = std::move(r.reason);
    last_ = StoredEpoch{};
    r.time = std::move(time);
    r.status = std::move(status);
    r.reason = std::move(reason);
    r.reason.clear();
  }
  iso_time(last_.record.time);
  last_.record.status = "ok";
  processed_ = false;
  state_ = CycleState::Wake;  // from here on the console gets Busy
  constexpr CycleState kSteps[] = {CycleState::Wake,        CycleState::PowerOn,  CycleState::WaitInstrument,
                                   CycleState::StationCheck, CycleState::Acquire,  CycleState::ReadLvdt,
                                   CycleState::Process,     CycleState::EvaluateAlarm};
  for (CycleState s : kSteps) {
    auto st = enter(s);
    if (st) continue;
    const std::string reason = std::string(to_string(s)) + ": " + st.message();
    if (last_.record.status == "ok") last_.record.status = "failed";
    last_.record.reason = reason;
    record_event(last_.record.status == "flagged" ? "warn" : "error", reason);
    if (st.code() == ControlError::Timeout && s >= CycleState::WaitInstrument && s <= CycleState::Acquire)
      power_cycle_next_ = true;
    break;
  }
  // Persist and queue are one transaction (the outbox shares the storage's connection): a
  // power cut before the commit leaves nothing of the epoch but raw files, which start()
  // removes; after it, the epoch, its results, the reference and the uplink records are
  // all there. Nothing is sent before the commit, so an epoch id never leaves twice.
  auto begun = db_.begin();
  if (!begun) record_event("error", "persist: " + begun.message());
  for (CycleState s : {CycleState::Persist, CycleState::Queue, CycleState::PowerDown}) {
    if (s == CycleState::PowerDown) commit_epoch(bool(begun));
    auto st = enter(s);
    if (st) continue;
    const std::string reason = std::string(to_string(s)) + ": " + st.message();
    if (s == CycleState::Persist && st.code() == ControlError::Timeout && begun) {
      discard_epoch(reason);
      continue;
    }
    record_event("error", reason);
    if (s == CycleState::Persist) fail_stored_epoch(reason);
  }
  last_epoch_time_ = last_.record.time;
  state_ = CycleState::Sleeping;
  ++epochs_run_;
  next_due_ += std::chrono::seconds(config_.schedule_interval_s);
  return last_;
}

void EpochCycle::commit_epoch(bool in_transaction) {
  if (in_transaction)
    if (auto st = db_.commit(); !st) {
      std::fprintf(stderr, "rgbdmon run: epoch %lld not stored: %s\n", (long long)last_.record.id, st.message().c_str());
      last_.record.id = 0;
      if (last_.reference) reference_id_ = 0, ring_.protect(0);
    }
  if (last_.record.id == 0) return;
  if (trace_) {
    char mark[40];
    std::snprintf(mark, sizeof mark, "committed %lld", (long long)last_.record.id);
    trace_(mark);
  }
  if (last_.record.alarm && dev_.uplink)  // the alarm goes now, whatever the transmit window
    if (auto st = dev_.uplink->service(now_ms()); !st) record_event("error", "queue: alarm not sent yet: " + st.message());
}

void EpochCycle::mark_failed(const std::string& reason) {
  auto& rec = last_.record;
  rec.reason = rec.status == "ok" ? reason : rec.reason + "; " + reason;
  rec.status = "failed";
}

void EpochCycle::fail_stored_epoch(const std::string& reason) {
  auto& rec = last_.record;
  if (rec.id == 0) return;  // not stored at all: the event (or stderr) is all there is
  mark_failed(reason);
  if (auto st = db_.update_epoch(rec); !st)
    std::fprintf(stderr, "rgbdmon run: epoch %lld not marked failed: %s\n", (long long)rec.id, st.message().c_str());
}

void EpochCycle::discard_epoch(const std::string& reason) {
  auto& rec = last_.record;
  db_.rollback();  // the epoch's rows, results, reference setting and events of persist
  if (rec.id > 0) {
    if (auto st = ring_.remove(rec.id); !st)
      std::fprintf(stderr, "rgbdmon run: raw files of epoch %lld not removed: %s\n", (long long)rec.id, st.message().c_str());
    core::PathBuffer reports;
    reports.format("%s/reports/%lld", data_dir_.c_str(), (long long)rec.id);
    if (reports.ok()) (void)core::remove_tree(reports.c_str());
  }
  mark_failed(reason);
  last_.reference = false;
  processed_ = false;  // nothing of its results is stored, none is queued
  rec.id = 0;
  if (auto id = db_.add_epoch(rec)) rec.id = *id;
  else std::fprintf(stderr, "rgbdmon run: failed epoch not stored (%s): %s\n", reason.c_str(), id.message().c_str());
  record_event("error", reason);
}

void EpochCycle::drop_bundle() {
  if (bundle_.empty()) return;
  core::remove_tree(bundle_.c_str());
  bundle_.clear();
}

void EpochCycle::drop_unpaired_export() {
  const auto deadline = dev_.step_clock->now() + t_.acquire;
  for (;;) {
    auto got = dev_.importer->poll();
    if (!got) return;
    if (*got) {
      drop_bundle();
      bundle_.assign(**got);
      drop_bundle();
      return;
    }
    if (dev_.step_clock->now() > deadline) return;
    dev_.step_clock->sleep_for(t_.import_poll);
  }
}

void EpochCycle::sleep_until_next() {
  state_ = CycleState::Sleeping;
  const auto now = dev_.schedule_clock->now();
  if (next_due_ > now) dev_.schedule_clock->sleep_for(next_due_ - now);
}

// --- the steps ---------------------------------------------------------------------------

EpochCycle::Step EpochCycle::wake() {
  if (dev_.on_wake) dev_.on_wake(epochs_run_);
  if (dev_.status_led)
    if (auto st = dev_.status_led->set(true); !st) record_event("warn", "status_led: " + st.message());
  if (dev_.wake_in) {  // high = the technician's button (or a wake source) is active
    auto level = dev_.wake_in->get();
    if (!level) record_event("warn", "wake_in: " + level.message());
    else if (*level) record_event("info", "wake: the wake input is active");
  }
  // ISO 8601 UTC times compare as text. The cycle's clock is monotonic; the time base comes
  // from the wall clock at start-up, which may have been set back (RTC lost, NTP step).
  if (!last_epoch_time_.empty() && last_.record.time < last_epoch_time_)
    record_event("warn", "clock: epoch time " + last_.record.time + " is before the previous epoch's " +
                             last_epoch_time_ + " (the clock went back)");
  return {};
}

EpochCycle::Step EpochCycle::power_on() {
  if (power_cycle_next_) {
    record_event("info", "power on: power-cycling the instrument after it stopped answering");
    if (auto st = dev_.instrument_power->set(false); !st) return fail(ControlError::Device, st.message());
    dev_.step_clock->sleep_for(t_.power_settle);
    power_cycle_next_ = false;
  }
  if (auto st = dev_.instrument_power->set(true); !st) return fail(ControlError::Device, st.message());
  dev_.step_clock->sleep_for(t_.power_settle);
  return {};
}

EpochCycle::Step EpochCycle::wait_instrument() {
  const auto deadline = dev_.step_clock->now() + t_.instrument;
  std::string last;
  for (int i = 0; i < t_.ping_attempts && dev_.step_clock->now() < deadline; ++i) {
    auto r = dev_.instrument->ping();
    if (r) return set_atmosphere();
    last = r.message();
  }
  return fail(ControlError::Timeout, "instrument does not answer after " + std::to_string(t_.ping_attempts) +
                                         " pings: " + last);
}

EpochCycle::Step EpochCycle::set_atmosphere() {
  const auto& a = config_.instrument;
  auto st = dev_.instrument->set_atmosphere(a.temperature_c, a.pressure_hpa);
  if (!st && st.code() != hal::instrument::InstrumentError::NotSupported)
    return fail(from_instrument(st.code()), "atmospheric correction: " + st.message());
  return {};
}

EpochCycle::Step EpochCycle::measure_control_points() {
  auto& check = station_;
  check.points.clear();  // reserved in start()
  check.tolerance_mm = config_.station_tolerance_mm;
  check.ok = true;
  auto& ins = *dev_.instrument;
  auto st = ins.station();
  if (!st) return fail(from_instrument(st.code()), st.message());
  const auto deadline = dev_.step_clock->now() + t_.station_check;
  const double axis_h = st->h + st->instrument_height;
  using hal::instrument::InstrumentError;
  if (auto t = ins.set_prism_target(true); !t && t.code() != InstrumentError::NotSupported)
    return fail(from_instrument(t.code()), "station check: " + t.message());
  for (const auto& cp : config_.control_points) {
    if (dev_.step_clock->now() > deadline)
      return fail(ControlError::Timeout, "station check took longer than " +
                                             std::to_string(t_.station_check.count()) + " ms");
    const double de = cp.x - st->e, dn = cp.y - st->n, dh = cp.h - axis_h;
    const double horiz = std::hypot(de, dn);
    hal::instrument::Angles aim{std::atan2(de, dn), std::atan2(horiz, dh)};
    if (aim.hz < 0) aim.hz += 2 * M_PI;
    if (auto p = ins.position(aim); !p) return fail(from_instrument(p.code()), cp.name + ": " + p.message());
    auto adjust = ins.fine_adjust();  // onto the prism (ATR); NoTarget: none near the aim
    if (!adjust && adjust.code() != InstrumentError::NotSupported && adjust.code() != InstrumentError::NoTarget)
      return fail(from_instrument(adjust.code()), cp.name + ": " + adjust.message());
    auto m = adjust || adjust.code() == InstrumentError::NotSupported
                 ? ins.measure()
                 : core::Result<hal::instrument::PolarMeasurement, InstrumentError>(adjust.error());
    console::ControlPointCheck c;
    c.name = cp.name;
    if (!m) {
      if (m.code() != hal::instrument::InstrumentError::NoTarget) return fail(from_instrument(m.code()), cp.name + ": " + m.message());
      c.deviation_mm = INFINITY;  // no target where it should be
    } else {
      const double sd = m->slope_distance, s = std::sin(m->v);
      const double e = st->e + sd * s * std::sin(m->hz), n = st->n + sd * s * std::cos(m->hz);
      const double h = axis_h + sd * std::cos(m->v);
      c.deviation_mm = 1000.0 * std::sqrt((e - cp.x) * (e - cp.x) + (n - cp.y) * (n - cp.y) + (h - cp.h) * (h - cp.h));
    }
    c.ok = c.deviation_mm <= check.tolerance_mm;
    check.ok = check.ok && c.ok;
    check.points.push_back(std::move(c));
  }
  return {};
}

EpochCycle::Step EpochCycle::station_check() {
  station_residual_mm_ = 0;
  if (!dev_.instrument->capabilities().motorized) return {};  // import only: nothing to aim at
  if (auto st = measure_control_points(); !st) return st;
  const auto* check = &station_;
  for (const auto& p : check->points) station_residual_mm_ = std::max(station_residual_mm_, p.deviation_mm);
  if (check->ok) return {};
  std::string why = "station moved beyond " + fmt("%.1f mm", check->tolerance_mm) + ":";
  for (const auto& p : check->points)
    if (!p.ok) why += " " + p.name + (std::isfinite(p.deviation_mm) ? " " + fmt("%.1f mm", p.deviation_mm) : " not found");
  last_.record.status = "flagged";
  return fail(ControlError::Failed, why + "; epoch not processed");
}

EpochCycle::Step EpochCycle::acquire() {
  const auto t0 = dev_.step_clock->now();
  if (auto st = dev_.instrument->take_image(); !st) return fail(from_instrument(st.code()), st.message());
  if (dev_.instrument->capabilities().image_download)
    if (auto st = download_.fetch(*dev_.instrument); !st) {
      drop_unpaired_export();
      return fail(from_instrument(st.code()), "image download: " + st.message());
    }
  if (dev_.step_clock->now() - t0 > t_.image)
    return fail(ControlError::Timeout, "the image took longer than " + std::to_string(t_.image.count()) + " ms");
  const auto deadline = dev_.step_clock->now() + t_.acquire;
  for (;;) {
    auto got = dev_.importer->poll();
    if (!got) return fail(ControlError::Failed, got.message());
    if (*got) {
      drop_bundle();  // a re-measurement replaces the first bundle
      bundle_.assign(**got);
      return load_bundle(bundle_.view());
    }
    if (dev_.step_clock->now() > deadline) {
      std::string why = "no complete bundle in " + dev_.importer->config().watch_dir.string() + " within " +
                        std::to_string(t_.acquire.count()) + " ms";
      for (const auto& p : dev_.importer->problems()) why += "; " + p;
      return fail(ControlError::Timeout, why);
    }
    dev_.step_clock->sleep_for(t_.import_poll);
  }
}

EpochCycle::Step EpochCycle::load_bundle(std::string_view dir) {
  if (auto st = meta_reader_.read(dir, meta_); !st) return fail(ControlError::Failed, st.message());
  const char* image = meta_reader_.image_file().c_str();
  const bool downloaded = download_.pending();
  if (downloaded)  // the instrument's image into the scan export's bundle (image_download.hpp)
    if (auto st = download_.write_into(image); !st) return fail(ControlError::Failed, "image download: " + st.message());
  if (auto st = image_reader_.read(image, grey_); !st) {
    if (!downloaded) return fail(ControlError::Failed, st.message());
    ImageDownload::discard_file(image);  // never store an image that does not decode
    download_.forget();
    return fail(ControlError::Failed, "downloaded image " + std::string(download_.image().file()) + " (" +
                                          std::to_string(download_.image().size) + " bytes): " + st.message());
  }
  if (downloaded)
    if (auto st = download_.remove_from_instrument(*dev_.instrument); !st)
      record_event("warn", "image download: the image stays on the instrument: " + st.message());
  cloud_.origin = meta_.station;
  if (auto st = core::io::read_point_cloud(meta_reader_.scan_file().c_str(), cloud_); !st)
    return fail(ControlError::Failed, st.message());
  return {};
}

EpochCycle::Step EpochCycle::read_sensor() {
  for (auto& v : lvdt_mm_) v.reset();
  if (dev_.lvdt_count == 0) return {};
  using hal::lvdt::SensorError;
  read_powered(dev_, std::chrono::milliseconds(config_.lvdt.warmup_ms), [&](size_t i, const LvdtResult& r) {
    if (r) {
      lvdt_mm_[i] = r->mm;
      return;
    }
    // A channel's fault leaves its value empty with a named warning; the epoch stays ok.
    const char* state = r.code() == SensorError::NoProbe ? "no probe" : r.code() == SensorError::OverRange ? "out of range" : "error";
    record_event("warn", "lvdt: " + dev_.lvdt[i].id + " " + state + ": " + r.message());
  });
  // The appliance's own readings replace the bundle's: never a number without a valid state.
  for (size_t i = 0; i < dev_.lvdt_count; ++i)
    for (auto& s : meta_.sensors)
      if (s.id == dev_.lvdt[i].id) s.reading_mm = lvdt_mm_[i];
  last_.record.lvdt_mm = lvdt_mm_[0];  // the epochs table keeps the first channel; all go to the uplink
  return {};
}

EpochCycle::Step EpochCycle::process() {
  const core::pipeline::EpochInput in{&meta_, &grey_, &cloud_, nullptr, meta_reader_.image_file().c_str(),
                                       meta_reader_.scan_file().c_str()};
  const core::Deadline deadline = step_deadline(*dev_.step_clock, step_start_, t_.process);
  const auto failed = [](const core::Status<core::pipeline::PipelineError>& st) {
    return fail(st.code() == core::pipeline::PipelineError::TimeLimit ? ControlError::Timeout : ControlError::Failed,
                st.message());
  };
  if (reference_id_ == 0) {
    if (auto st = processor_->set_reference(in, deadline); !st) return failed(st);
    last_.reference = true;
    return {};
  }
  if (auto st = processor_->process(in, result_, deadline); !st) return failed(st);
  processed_ = true;
  last_.record.features = std::int64_t(result_.points.size());
  last_.record.mean_dh_mm = result_.dh.mean;
  count_alarm_candidates();
  last_.record.max_dh_mm = last_.max_abs_dh_mm;
  return {};
}

void EpochCycle::count_alarm_candidates() {
  last_.significant = 0;
  last_.max_abs_dh_mm = 0;
  for (const auto& p : result_.points) {
    const double dh = std::abs(p.d_mm.z());
    last_.max_abs_dh_mm = std::max(last_.max_abs_dh_mm, dh);
    if (p.test.significant && dh > config_.alarm_dh_limit_mm) ++last_.significant;
  }
  const double needed = std::max(double(t_.alarm_min_points), t_.alarm_min_fraction * double(result_.points.size()));
  last_.record.significant = last_.significant >= needed;
}

EpochCycle::Step EpochCycle::evaluate_alarm() {
  if (!processed_ || !last_.record.significant) return {};
  // Re-measure once: image + scan, LVDT and processing again; the alarm needs both.
  char msg[128];  // the alarm path makes no allocation either
  std::snprintf(msg, sizeof msg, "alarm: %d significant points beyond %.2f mm; re-measuring to confirm",
                last_.significant, config_.alarm_dh_limit_mm);
  record_event("warn", msg);
  last_.remeasured = true;
  for (CycleState s : {CycleState::Acquire, CycleState::ReadLvdt, CycleState::Process})
    if (auto st = enter(s); !st) return st;
  state_ = CycleState::EvaluateAlarm;
  if (!last_.record.significant) return {};
  last_.record.alarm = true;
  std::snprintf(msg, sizeof msg, "alarm: confirmed, max |dh| %.2f mm", last_.max_abs_dh_mm);
  record_event("error", msg);
  if (dev_.alarm_out)
    if (auto st = dev_.alarm_out->set(true); !st) return fail(ControlError::Device, st.message());
  return {};
}

EpochCycle::Step EpochCycle::persist() {
  // The step's limit: SQLite's statements are interrupted and the raw-file copy stops once
  // it has passed (run_epoch_now() then rolls the epoch back: discard_epoch()). The bundle
  // leaves the import store whatever happens: the ring is the only raw store.
  persist_deadline_ = step_deadline(*dev_.step_clock, step_start_, t_.persist);
  db_.set_deadline(&persist_deadline_);
  struct Done {
    EpochCycle* c;
    ~Done() {
      c->db_.set_deadline(nullptr);
      c->drop_bundle();
    }
  } done{this};
  const auto failed = [this](const std::string& why) {
    return fail(persist_deadline_.expired() ? ControlError::Timeout : ControlError::Failed, why);
  };
  auto& rec = last_.record;
  auto id = db_.add_epoch(rec);
  if (!id) return failed(id.message());
  rec.id = *id;
  if (processed_) {
    rows_.clear();
    for (const auto& p : result_.points) {
      if (rows_.size() == rows_.capacity()) break;  // capacity: features
      rows_.push_back({p.id, p.ref_u, p.ref_v, p.cur_u, p.cur_v, p.d_mm.x(), p.d_mm.y(), p.d_mm.z(), p.d3d_mm,
                       p.sigma_dh_mm});
    }
    if (auto st = db_.add_results(rec.id, rows_); !st) return failed(st.message());
    if (t_.reports) {  // data/reports/<id>/, paths on the stack
      if (persist_deadline_.expired())
        return failed("time limit " + std::to_string(t_.persist.count()) + " ms reached before the reports");
      core::PathBuffer dir, file;
      dir.format("%s/reports/%lld", data_dir_.c_str(), (long long)rec.id);
      if (const int err = dir.ok() ? core::make_directories(dir.c_str()) : ENAMETOOLONG)
        return failed(core::strprintf("%s/reports: cannot create the epoch's folder: %s", data_dir_.c_str(),
                                      std::strerror(err)));
      file.join(dir.view(), "displacements.csv");
      if (auto st = core::report::write_displacements_csv(file.c_str(), result_); !st) return failed(st.message());
      file.join(dir.view(), "dh_map.png");
      if (auto st = core::report::write_dh_map(file.c_str(), grey_, result_); !st) return failed(st.message());
      file.join(dir.view(), "deflection.png");
      if (auto st = core::report::write_deflection_plot(file.c_str(), result_, meta_.sensors, &previous_profile_,
                                                        &previous_profile_);
          !st)
        return failed(st.message());
    }
  }
  if (!bundle_.empty()) {
    if (trace_) trace_("raw files");
    if (auto st = ring_.store_dir(rec.id, bundle_.c_str(), persist_deadline_); !st) return failed(st.message());
  }
  if (last_.reference && rec.status == "ok") {
    if (auto st = db_.set_reference(rec.id); !st) return failed(st.message());
    reference_id_ = rec.id;
    ring_.protect(rec.id);
    record_event("info", "reference: epoch " + std::to_string(rec.id) + " is the reference");
  }
  return {};
}

std::int64_t EpochCycle::now_ms() const {
  return (time_base_s_ + std::chrono::duration_cast<std::chrono::seconds>(dev_.schedule_clock->now().time_since_epoch()).count()) *
         1000;
}

EpochCycle::Step EpochCycle::queue() {
  if (!dev_.uplink || last_.record.id == 0) return {};
  using namespace core::wire;
  const auto um = [](double mm) { return std::int32_t(std::lround(std::clamp(mm, -2e6, 2e6) * 1000.0)); };
  const auto& r = last_.record;
  auto& s = wire_summary_;
  s.epoch_id = std::to_string(r.id);
  s.time_s = time_base_s_ + std::chrono::duration_cast<std::chrono::seconds>(
                                dev_.schedule_clock->now().time_since_epoch()).count();
  s.reference_epoch = std::to_string(reference_id_);
  s.station_check = r.status == "flagged" ? StationCheck::Failed : r.status == "failed" ? StationCheck::NotRun : StationCheck::Ok;
  s.station_residual_um = std::isfinite(station_residual_mm_) ? um(station_residual_mm_) : INT32_MAX;
  s.lvdt_count = 0;
  static_assert(hal::lvdt::kMaxChannels <= core::wire::kMaxLvdt);
  for (size_t i = 0; i < dev_.lvdt_count; ++i)
    if (lvdt_mm_[i]) s.lvdt[s.lvdt_count++] = {dev_.lvdt[i].id, um(*lvdt_mm_[i])};
  s.dh = {};
  wire_points_.clear();
  if (processed_) {
    s.dh = {std::uint32_t(result_.dh.n), um(result_.dh.mean), um(result_.dh.sd), um(result_.dh.min), um(result_.dh.max)};
    for (const auto& p : result_.points) {
      if (wire_points_.size() == wire_points_.capacity()) break;
      wire_points_.push_back({std::uint32_t(p.id), um(p.d_mm.x()), um(p.d_mm.y()), um(p.d_mm.z()),
                              std::uint32_t(um(p.sigma_dh_mm))});
    }
  }
  s.significant = std::uint32_t(last_.significant);
  s.alarm = r.alarm ? AlarmState::Alarm : r.significant ? AlarmState::Watch : AlarmState::None;
  const std::int64_t now_ms = s.time_s * 1000;
  if (auto st = dev_.uplink->submit(s, wire_points_, now_ms); !st) return fail(ControlError::Failed, st.message());
  if (last_.reference && reference_id_ == r.id)
    if (auto st = submit_geometry(true); !st) return st;
  return {};  // an alarm is sent once the epoch is committed (commit_epoch)
}

EpochCycle::Step EpochCycle::submit_geometry(bool queue) {
  if (!dev_.uplink || reference_id_ == 0) return {};
  processor_->reference_features(ref_features_);
  wire_geometry_.clear();
  const auto dmm = [](double m) { return std::int64_t(std::llround(m * 1e4)); };
  const auto dpx = [](double px) { return std::int32_t(std::lround(std::clamp(px, -1e8, 1e8) * 10.0)); };
  for (const auto& f : ref_features_)
    wire_geometry_.push_back({std::uint32_t(f.id), dmm(f.world.x()), dmm(f.world.y()), dmm(f.world.z()), dpx(f.u), dpx(f.v)});
  if (auto st = core::report::encode_thumbnail(grey_, kThumbnailWidth, kThumbnailBytes, thumbnail_); !st)
    return fail(ControlError::Failed, "geometry: " + st.message());
  core::wire::GeometryHeader h{config_.appliance_id, std::to_string(reference_id_), std::uint32_t(grey_.cols),
                               std::uint32_t(grey_.rows)};
  for (const auto& sr : meta_.sensors)  // meta_ is the reference epoch's here
    if (sr.position && h.sensor_count < h.sensors.size())
      h.sensors[h.sensor_count++] = {sr.id, dmm(sr.position->x()), dmm(sr.position->y()), dmm(sr.position->z())};
  if (auto st = dev_.uplink->submit_geometry(h, wire_geometry_, thumbnail_, now_ms(), queue); !st)
    return fail(ControlError::Failed, st.message());
  return {};
}

EpochCycle::Step EpochCycle::power_down() {
  for (auto* line : {dev_.instrument_power, dev_.sensor_power, dev_.status_led})
    if (line)
      if (auto st = line->set(false); !st) return fail(ControlError::Device, st.message());
  return {};
}

EpochCycle::Step EpochCycle::load_reference(std::int64_t id) {
  if (!ring_.has(id)) return fail(ControlError::Failed, "reference epoch " + std::to_string(id) + ": no raw files in " + ring_.epoch_dir(id).string());
  if (auto st = load_bundle(ring_.epoch_dir(id).native()); !st) return fail(ControlError::Failed, "reference epoch " + std::to_string(id) + ": " + st.message());
  const core::pipeline::EpochInput in{&meta_, &grey_, &cloud_, nullptr, meta_reader_.image_file().c_str(),
                                       meta_reader_.scan_file().c_str()};
  if (auto st = processor_->set_reference(in); !st) return fail(ControlError::Failed, "reference epoch " + std::to_string(id) + ": " + st.message());
  reference_id_ = id;
  ring_.protect(id);
  return {};
}

// --- the console -------------------------------------------------------------------------

console::ApplianceStatus EpochCycle::status() {
  console::ApplianceStatus s;
  s.state = to_string(state_);
  if (last_.record.id) s.last_epoch = last_.record.id;
  const auto left = std::chrono::duration_cast<std::chrono::seconds>(next_due_ - dev_.schedule_clock->now());
  const std::time_t t = std::time_t(time_base_s_ +
      std::chrono::duration_cast<std::chrono::seconds>(dev_.schedule_clock->now().time_since_epoch()).count() + left.count());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  s.next_epoch_time = buf;
  return s;
}

core::Result<console::EpochOutcome, ControlError> EpochCycle::run_epoch() {
  if (state_ != CycleState::Sleeping) return fail(ControlError::Busy, std::string("epoch cycle is in step ") + to_string(state_));
  // Called from the console server: no re-entry into it from between the steps.
  auto hook = std::exchange(between_steps_, nullptr);
  const auto& e = run_epoch_now();
  between_steps_ = std::move(hook);
  console::EpochOutcome o;
  o.epoch_id = e.record.id;
  o.summary = e.record.status + (e.record.reason.empty() ? "" : " (" + e.record.reason + ")") + ", " +
              std::to_string(e.record.features) + " features, max |dh| " + fmt("%.3f mm", e.max_abs_dh_mm) +
              (e.record.alarm ? ", ALARM" : "");
  if (e.record.status == "failed") return fail(ControlError::Failed, o.summary);
  return o;
}

core::Result<std::vector<console::LvdtValue>, ControlError> EpochCycle::read_lvdt() {
  if (dev_.lvdt_count == 0) return fail(ControlError::Unavailable, "no LVDT configured");
  if (state_ != CycleState::Sleeping) return fail(ControlError::Busy, std::string("epoch cycle is in step ") + to_string(state_));
  std::vector<console::LvdtValue> out(dev_.lvdt_count);
  using hal::lvdt::SensorError;
  size_t failed = 0;
  std::optional<core::Error<ControlError>> first_error;
  read_powered(dev_, std::chrono::milliseconds(config_.lvdt.warmup_ms), [&](size_t i, const LvdtResult& r) {
    out[i].id = dev_.lvdt[i].id;
    if (r) {
      out[i].mm = r->mm;
      out[i].state = "ok";
    } else if (r.code() == SensorError::NoProbe || r.code() == SensorError::OverRange) {
      out[i].state = r.code() == SensorError::NoProbe ? "no probe" : "out of range";
    } else {
      out[i].state = (r.code() == SensorError::Timeout ? "timeout: " : "error: ") + r.message();
      ++failed;
      if (!first_error)
        first_error = fail(r.code() == SensorError::Timeout ? ControlError::Timeout : ControlError::Device, r.message());
    }
  });
  if (failed == out.size()) return *first_error;  // nothing answered: the line or the port
  return out;
}

core::Result<console::InstrumentInfo, ControlError> EpochCycle::ping_instrument() {
  if (state_ != CycleState::Sleeping) return fail(ControlError::Busy, std::string("epoch cycle is in step ") + to_string(state_));
  if (auto st = power_on(); !st) return st.error();
  const auto t0 = dev_.step_clock->now();
  auto r = dev_.instrument->ping();
  const auto t1 = dev_.step_clock->now();
  // CSV_GetInstrumentName / CSV_GetInstrumentNo / CSV_GetSWVersion on a GeoCOM instrument
  auto id = r ? dev_.instrument->identity()
              : core::Result<hal::instrument::InstrumentIdentity, hal::instrument::InstrumentError>(r.error());
  (void)power_down();
  if (!r) return fail(from_instrument(r.code()), r.message());
  console::InstrumentInfo info;
  info.model = "GeoCOM multi-station";
  info.firmware = "";
  if (id) {
    info.model = id->name + ", instrument no. " + id->serial;
    info.firmware = id->firmware;
  } else if (id.code() != hal::instrument::InstrumentError::NotSupported) {
    return fail(from_instrument(id.code()), id.message());
  }
  info.round_trip_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  return info;
}

core::Result<console::StationCheckReport, ControlError> EpochCycle::check_station() {
  if (state_ != CycleState::Sleeping) return fail(ControlError::Busy, std::string("epoch cycle is in step ") + to_string(state_));
  if (auto st = power_on(); !st) return st.error();
  auto st = measure_control_points();
  (void)power_down();
  if (!st) return st.error();
  return station_;
}

std::vector<console::SelfTestItem> EpochCycle::self_test() {
  std::vector<console::SelfTestItem> items;
  auto ping = ping_instrument();
  items.push_back({"instrument", bool(ping), ping ? fmt("%.1f ms round trip", ping->round_trip_ms) : ping.message()});
  auto lvdt = read_lvdt();
  bool all_ok = bool(lvdt);
  std::string states;
  if (lvdt)
    for (const auto& v : *lvdt) {
      all_ok = all_ok && v.state == "ok";
      states += (states.empty() ? "" : ", ") + (lvdt->size() > 1 ? v.id + " " : std::string()) + v.state;
    }
  items.push_back({"lvdt", all_ok, lvdt ? states : lvdt.message()});
  return items;
}

void EpochCycle::reference_changed(std::int64_t epoch_id) {
  if (auto st = load_reference(epoch_id); !st) {
    record_event("error", "reference: " + st.message());
  } else {
    record_event("info", "reference: epoch " + std::to_string(epoch_id) + " set from the console");
    if (auto g = submit_geometry(true); !g) record_event("error", "reference: " + g.message());
  }
}

void EpochCycle::config_changed(const core::config::Config& config) {
  // Capacities and devices are fixed at start-up; schedule, station and alarm settings apply.
  config_.schedule_interval_s = config.schedule_interval_s;
  config_.station_tolerance_mm = config.station_tolerance_mm;
  config_.control_points = config.control_points;
  station_.points.reserve(config_.control_points.size());
  config_.alarm_dh_limit_mm = config.alarm_dh_limit_mm;
  config_.alarm_significance = config.alarm_significance;
}

}  // namespace firmware::cycle
