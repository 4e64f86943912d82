#include "firmware/cycle/epoch_cycle.hpp"

#include <cstdio>
#include <string>
#include <thread>
#include <utility>

namespace firmware::cycle {

using console::ControlError;
using core::fail;
using storage::EpochStatus;
using storage::EventLevel;

EpochCycle::EpochCycle(const firmware::config::Config& config, CycleDevices devices, storage::Storage& db,
                       storage::RawRing& ring, const std::filesystem::path& data_dir, CycleSettings timeouts)
    : c_(config, std::move(devices), db, ring, data_dir, timeouts) {}

EpochCycle::~EpochCycle() = default;

core::Status<CycleError> EpochCycle::start() {
  const auto& dev = c_.dev;
  if (!dev.instrument || !dev.instrument_power || !dev.importer || !dev.schedule_clock || !dev.step_clock)
    return fail(CycleError::Config, "epoch cycle: instrument, instrument_power, importer and clocks are required");
  const auto& cap = c_.config.capacities;
  if (cap.image_width < 1 || cap.image_height < 1 || cap.scan_points < 1 || cap.features < 1)
    return fail(CycleError::Config, "epoch cycle: [capacities] must all be positive");
  c_.reserve();
  mapper_.reserve(size_t(cap.features), c_.config.appliance_id);
  reference_.reserve(size_t(cap.features));

  // Raw files of the newest epochs without a row: a power cut came between their raw
  // writes and their commit (persist writes them inside the transaction).
  auto& db = c_.db;
  auto& ring = c_.ring;
  while (ring.newest() > 0) {
    auto e = db.epoch(ring.newest());
    if (e || e.code() != storage::StorageError::NotFound) break;
    if (auto st = ring.remove(ring.newest()); !st) return fail(CycleError::Storage, st.message());
  }
  auto ref = db.reference();
  if (!ref) return fail(CycleError::Storage, ref.message());
  std::int64_t id = *ref;
  if (id == 0 && c_.config.reference_epoch > 0) id = c_.config.reference_epoch;
  if (id > 0) {
    if (auto st = reference_.load(c_, id); !st) return fail(CycleError::Reference, st.message());
    if (auto st = reference_.submit_geometry(c_, false); !st)
      c_.event(EventLevel::Error, "reference: geometry: " + st.message());
    if (*ref == 0)
      if (auto st = db.set_reference(id); !st) return fail(CycleError::Reference, st.message());
  }
  if (auto n = db.epoch_count()) c_.epochs_run = *n;
  std::vector<storage::EpochRecord> newest;
  newest.reserve(1);
  if (db.recent_epochs(1, newest) && !newest.empty()) c_.last_epoch_time = newest[0].time;
  return {};
}

StepStatus EpochCycle::enter(CycleState s) {
  if (s == CycleState::Wake && c_.between_steps) c_.between_steps();  // once before the first step too
  if (c_.dev.watchdog)
    if (auto st = c_.dev.watchdog->kick(); !st) c_.event(EventLevel::Warn, "watchdog: " + st.message());
  c_.state = s;
  c_.step_start = c_.last_progress = c_.dev.step_clock->now();  // the steps' limits count from here
  if (c_.trace) c_.trace(to_string(s));
  if (s < CycleState::Persist && c_.cancelled()) return fail(ControlError::Failed, StepContext::kCancelled);
  StepStatus st = run_step(s);
  const auto limit = c_.settings.limit(s);  // a step that is not cut short is checked afterwards
  if (st && limit.count() > 0 && c_.dev.step_clock->now() - c_.step_start > limit)
    return fail(ControlError::Timeout, "took longer than " + std::to_string(limit.count()) + " ms");
  // The console between the steps, still in this one: a cancel it takes now, or one that came
  // while the step finished anyway (during its last poll), is this step's, as the console said.
  if (c_.between_steps) c_.between_steps();
  if (st && s < CycleState::Persist && c_.cancelled()) return fail(ControlError::Failed, StepContext::kCancelled);
  return st;
}

StepStatus EpochCycle::run_step(CycleState s) {
  switch (s) {
    case CycleState::Wake: return wake_.run(c_);
    case CycleState::PowerOn: return power_.on(c_);
    case CycleState::WaitInstrument: return wait_instrument_.run(c_);
    case CycleState::StationCheck: return station_check_.run(c_);
    case CycleState::Acquire: return acquire_.run(c_);
    case CycleState::ReadLvdt: return lvdt_.run(c_);
    case CycleState::Process: return process_.run(c_);
    case CycleState::EvaluateAlarm: return alarm_.run(c_, *this);
    case CycleState::Persist: return persist_.run(c_);
    case CycleState::Queue: return queue_.run(c_);
    case CycleState::PowerDown: return power_.off(c_);
    case CycleState::Sleeping: return {};
  }
  return {};
}

const StoredEpoch& EpochCycle::run_epoch_now() {
  auto& last = c_.last;
  {  // a fresh summary whose strings keep their buffers (reserved in start())
    auto& r = last.record;
    std::string time = std::move(r.time), status = std::move(r.status), reason = std::move(r.reason);
    last = StoredEpoch{};
    r.time = std::move(time);
    r.status = std::move(status);
    r.reason = std::move(reason);
    r.reason.clear();
  }
  c_.iso_now(last.record.time);
  last.set_status(EpochStatus::Ok);
  c_.processed = false;
  c_.cancel = false;  // a cancel asks to stop the running epoch, not a later one
  c_.cycle_thread = std::this_thread::get_id();
  c_.state = CycleState::Wake;  // from here on the console gets Busy
  constexpr CycleState kSteps[] = {CycleState::Wake,        CycleState::PowerOn,  CycleState::WaitInstrument,
                                   CycleState::StationCheck, CycleState::Acquire,  CycleState::ReadLvdt,
                                   CycleState::Process,     CycleState::EvaluateAlarm};
  for (CycleState s : kSteps) {
    auto st = enter(s);
    if (st) continue;
    const std::string reason = std::string(to_string(s)) + ": " + st.message();
    if (c_.cancelled()) last.set_status(EpochStatus::Cancelled);  // whatever the step said
    else if (last.status == EpochStatus::Ok) last.set_status(EpochStatus::Failed);
    last.record.reason = reason;
    c_.event(last.status == EpochStatus::Flagged || last.status == EpochStatus::Cancelled ? EventLevel::Warn
                                                                                         : EventLevel::Error,
             reason);
    if (st.code() == ControlError::Timeout && s >= CycleState::WaitInstrument && s <= CycleState::Acquire)
      c_.power_cycle_next = true;
    break;
  }
  // Persist and queue are one transaction (the outbox shares the storage's connection): a
  // power cut before the commit leaves nothing of the epoch but raw files, which start()
  // removes; after it, the epoch, its results, the reference and the uplink records are
  // all there. Nothing is sent before the commit, so an epoch id never leaves twice.
  auto begun = c_.db.begin();
  if (!begun) c_.event(EventLevel::Error, "persist: " + begun.message());
  for (CycleState s : {CycleState::Persist, CycleState::Queue, CycleState::PowerDown}) {
    if (s == CycleState::PowerDown) commit_epoch(bool(begun));
    auto st = enter(s);
    if (st) continue;
    const std::string reason = std::string(to_string(s)) + ": " + st.message();
    if (s == CycleState::Persist && st.code() == ControlError::Timeout && begun) {
      rollback_.discard(c_, reason);
      continue;
    }
    c_.event(EventLevel::Error, reason);
    if (s == CycleState::Persist) rollback_.fail_stored(c_, reason);
  }
  c_.last_epoch_time = last.record.time;
  c_.state = CycleState::Sleeping;
  ++c_.epochs_run;
  c_.next_due += std::chrono::seconds(c_.config.schedule_interval_s);
  return last;
}

void EpochCycle::commit_epoch(bool in_transaction) {
  auto& rec = c_.last.record;
  if (in_transaction)
    if (auto st = c_.db.commit(); !st) {
      std::fprintf(stderr, "rgbdmon run: epoch %lld not stored: %s\n", (long long)rec.id, st.message().c_str());
      rec.id = 0;
      if (c_.last.reference) c_.reference_id = 0, c_.ring.protect(0);
    }
  if (rec.id == 0) return;
  if (c_.trace) {
    char mark[40];
    std::snprintf(mark, sizeof mark, "committed %lld", (long long)rec.id);
    c_.trace(mark);
  }
  if (rec.alarm && c_.dev.uplink)  // the alarm goes now, whatever the transmit window
    if (auto st = c_.dev.uplink->service(now_ms()); !st)
      c_.event(EventLevel::Error, "queue: alarm not sent yet: " + st.message());
}

void EpochCycle::sleep_until_next() {
  c_.state = CycleState::Sleeping;
  const auto now = c_.dev.schedule_clock->now();
  if (c_.next_due > now) c_.dev.schedule_clock->sleep_for(c_.next_due - now);
}

}  // namespace firmware::cycle
