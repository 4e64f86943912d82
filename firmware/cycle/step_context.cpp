#include "firmware/cycle/step_context.hpp"

#include <cstdio>
#include <utility>

#include "core/common/iso_time.hpp"

namespace firmware::cycle {

StepContext::StepContext(const firmware::config::Config& cfg, CycleDevices devices, storage::Storage& database,
                         storage::RawRing& raw_ring, const std::filesystem::path& data, CycleSettings s)
    : config(cfg), dev(std::move(devices)), db(database), ring(raw_ring), data_dir(data), settings(s) {
  if (dev.step_clock) started = dev.step_clock->now();
}

void StepContext::reserve() {
  const auto& cap = config.capacities;
  core::pipeline::ProcessorConfig pc;
  pc.capacities.max_width = int(cap.image_width);
  pc.capacities.max_height = int(cap.image_height);
  pc.capacities.max_points = size_t(cap.scan_points);
  pc.matcher.max_features = int(cap.features);
  pc.matcher.threads = 2;
  pc.alpha = config.alarm_significance;
  processor = std::make_unique<core::pipeline::EpochProcessor>(pc);
  processor->reserve(result);
  grey.create(int(cap.image_height), int(cap.image_width), CV_8U);
  if (dev.instrument->capabilities().image_download) {
    download.reserve(cap.image_width, cap.image_height);
    meta_reader.require_image(false);  // the export's image file is the downloaded one
  }
  cloud = core::io::PointCloud(size_t(cap.scan_points));
  const auto offer = [](void* p) {  // a line if one is due; a cancelled epoch stops the transfer
    auto* c = static_cast<StepContext*>(p);
    c->progress();
    return !c->cancelled();
  };
  image_meter.set_observer(offer, this);
  scan_meter.set_observer(offer, this);
  cloud.progress = &scan_meter;
  dev.instrument->watch_downloads(&image_meter);
  meta.sensors.reserve(8);
  event_.time.reserve(32);
  event_.message.reserve(512);
  station.points.reserve(config.control_points.size());
  last.record.time.reserve(32);
  last.record.status.reserve(16);
  next_due = dev.schedule_clock->now();
}

void StepContext::event(storage::EventLevel level, std::string_view message) {
  storage::EventRecord& e = event_;
  iso_now(e.time);
  e.level = storage::to_string(level);
  e.source = "cycle";
  e.message.assign(message);
  if (auto st = db.add_event(e); !st) std::fprintf(stderr, "rgbdmon run: event not stored: %s\n", st.message().c_str());
}

std::int64_t StepContext::now_s() const {
  return time_base_s +
         std::chrono::duration_cast<std::chrono::seconds>(dev.schedule_clock->now().time_since_epoch()).count();
}

void StepContext::iso_now(std::string& out) const { out = core::iso_utc(now_s()).text; }

core::Deadline StepContext::step_deadline(std::chrono::milliseconds limit, bool watch) {
  if (limit.count() <= 0 && !watch) return {};
  const auto now = [](const void* c) { return static_cast<const hal::clock::Clock*>(c)->now().time_since_epoch(); };
  if (!watch) return core::Deadline::at(step_start.time_since_epoch() + limit, limit, now, dev.step_clock);
  const auto watched = [](const void* p) {
    auto* c = static_cast<StepContext*>(const_cast<void*>(p));
    if (c->cancelled()) return core::Deadline::Ticks::max();
    if (std::this_thread::get_id() == c->cycle_thread)  // worker threads only read the clock
      c->progress(c->processor ? c->processor->progress() : NAN);
    return c->dev.step_clock->now().time_since_epoch();
  };
  const auto until = limit.count() > 0 ? step_start.time_since_epoch() + limit : core::Deadline::Ticks::max();
  return core::Deadline::at(until, limit, watched, this);
}

void StepContext::progress(double fraction) {
  if (!progress_sink || settings.progress.count() <= 0 || cancelled()) return;  // none after a cancel
  const auto now = dev.step_clock->now();
  if (now - last_progress < settings.progress) return;
  last_progress = now;
  const char* part = nullptr;
  if (std::isnan(fraction))
    for (auto [meter, name] : {std::pair{&image_meter, "image"}, std::pair{&scan_meter, "scan"}})
      if (!std::isnan(meter->fraction())) {
        fraction = meter->fraction();
        part = name;
      }
  progress_sink(
      {to_string(state), std::chrono::duration_cast<std::chrono::milliseconds>(now - step_start), fraction, part});
}

core::pipeline::EpochInput StepContext::input() const {
  return {&meta, &grey, &cloud, nullptr, meta_reader.image_file().c_str(), meta_reader.scan_file().c_str()};
}

}  // namespace firmware::cycle
