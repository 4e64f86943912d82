#include "firmware/cycle/cycle_control.hpp"

#include <algorithm>
#include <filesystem>
#include <utility>

#include "core/common/iso_time.hpp"
#include "core/common/strings.hpp"
#include "firmware/cycle/epoch_cycle.hpp"
#include "firmware/cycle/instrument_errors.hpp"

namespace firmware::cycle {

using console::ControlError;
using core::fail;
using storage::EventLevel;

StepStatus CycleControl::idle() const {
  if (c_.state != CycleState::Sleeping)
    return fail(ControlError::Busy, std::string("epoch cycle is in step ") + to_string(c_.state));
  return {};
}

console::ApplianceStatus CycleControl::status() {
  console::ApplianceStatus s;
  s.state = to_string(c_.state);
  if (c_.last.record.id) s.last_epoch = c_.last.record.id;
  const auto left = std::chrono::duration_cast<std::chrono::seconds>(c_.next_due - c_.dev.schedule_clock->now());
  s.next_epoch_time = core::iso_utc(c_.now_s() + left.count()).text;
  s.cycle_uptime_s = std::chrono::duration_cast<std::chrono::seconds>(c_.dev.step_clock->now() - c_.started).count();
  s.clock_sync = c_.dev.clock_sync ? c_.dev.clock_sync() : "";
  const auto& sc = c_.station;
  if (c_.station_time_s) {
    double worst = 0;
    for (const auto& p : sc.points) worst = std::max(worst, p.deviation_mm);
    s.station_check = core::strprintf("%s, max %.1f of %.1f mm, ", sc.ok ? "ok" : "MOVED", worst, sc.tolerance_mm) +
                      core::iso_utc(*c_.station_time_s).text;
  } else {
    s.station_check = c_.dev.instrument->capabilities().motorized ? "none since start-up" : "none (import only)";
  }
  s.alarm = c_.alarm_epoch ? "ALARM since epoch " + std::to_string(c_.alarm_epoch) + " (output latched on)" : "clear";
  if (const auto* up = c_.dev.uplink) {
    s.uplink = up->consecutive_failures() == 0
                   ? std::string("ok")
                   : core::strprintf("failing (%d in a row): ", up->consecutive_failures()) + up->last_failure();
    if (auto n = c_.dev.uplink->pending()) s.outbox_depth = *n;
    const auto stored = c_.dev.uplink->stored_last_delivery_ms();  // this process's, or an earlier one's
    const std::int64_t last = stored && *stored ? *stored : up->last_delivery_ms();
    s.last_delivery = last ? core::iso_utc(last / 1000).text : std::string("never");
  } else {
    s.uplink = "not configured ([uplink] host)";
  }
  std::error_code ec;
  if (const auto space = std::filesystem::space(c_.data_dir, ec); !ec) {
    s.disk_free_bytes = space.available;
    s.disk_total_bytes = space.capacity;
  }
  if (c_.dev.watchdog)
    s.watchdog = core::strprintf("kicked at every step, %lld s timeout", (long long)c_.dev.watchdog->timeout().count());
  else
    s.watchdog = "none";
  s.supply = c_.dev.supply ? c_.dev.supply() : "none";
  return s;
}

core::Result<console::EpochOutcome, ControlError> CycleControl::run_epoch() {
  if (auto st = idle(); !st) return st.error();
  // Called from the console server: no re-entry into it from between the steps.
  auto hook = std::exchange(c_.between_steps, nullptr);
  const auto& e = cycle_.run_epoch_now();
  c_.between_steps = std::move(hook);
  console::EpochOutcome o;
  o.epoch_id = e.record.id;
  o.summary = e.record.status + (e.record.reason.empty() ? "" : " (" + e.record.reason + ")") + ", " +
              std::to_string(e.record.features) + " features, max |dh| " +
              core::strprintf("%.3f mm", e.max_abs_dh_mm) + (e.record.alarm ? ", ALARM" : "");
  if (e.status == storage::EpochStatus::Failed) return fail(ControlError::Failed, o.summary);
  return o;
}

core::Result<std::string, ControlError> CycleControl::cancel_epoch() {
  if (c_.state == CycleState::Sleeping) return fail(ControlError::Unavailable, "no epoch is being measured");
  if (c_.state >= CycleState::Persist)
    return fail(ControlError::Busy, std::string("too late: the epoch is in step ") + to_string(c_.state));
  cycle_.cancel();
  return std::string(to_string(c_.state));
}

core::Result<std::vector<console::LvdtValue>, ControlError> CycleControl::read_lvdt() {
  if (c_.dev.lvdt_count > 0)  // without one: Unavailable, busy or not
    if (auto st = idle(); !st) return st.error();
  return steps_.lvdt.read_for_console(c_);
}

core::Result<console::InstrumentInfo, ControlError> CycleControl::ping_instrument() {
  if (auto st = idle(); !st) return st.error();
  if (auto st = steps_.power.on(c_); !st) return st.error();
  auto& ins = *c_.dev.instrument;
  const auto t0 = c_.dev.step_clock->now();
  auto r = ins.ping();
  const auto t1 = c_.dev.step_clock->now();
  // CSV_GetInstrumentName / CSV_GetInstrumentNo / CSV_GetSWVersion on a GeoCOM instrument
  auto id = r ? ins.identity()
              : core::Result<hal::instrument::InstrumentIdentity, hal::instrument::InstrumentError>(r.error());
  (void)steps_.power.off(c_);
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

core::Result<console::StationCheckReport, ControlError> CycleControl::check_station() {
  if (auto st = idle(); !st) return st.error();
  if (auto st = steps_.power.on(c_); !st) return st.error();
  auto st = steps_.station.measure(c_);
  (void)steps_.power.off(c_);
  if (!st) return st.error();
  return c_.station;
}

std::vector<console::SelfTestItem> CycleControl::self_test() {
  std::vector<console::SelfTestItem> items;
  auto ping = ping_instrument();
  items.push_back({"instrument", bool(ping), ping ? core::strprintf("%.1f ms round trip", ping->round_trip_ms) : ping.message()});
  auto lvdt = read_lvdt();
  bool all_ok = bool(lvdt);
  std::string states;
  if (lvdt)
    for (const auto& v : *lvdt) {
      all_ok = all_ok && v.state == console::LvdtState::Ok;
      states += (states.empty() ? "" : ", ") + (lvdt->size() > 1 ? v.id + " " : std::string()) + v.state_text();
    }
  items.push_back({"lvdt", all_ok, lvdt ? states : lvdt.message()});
  return items;
}

void CycleControl::reference_changed(std::int64_t epoch_id) {
  if (auto st = steps_.reference.load(c_, epoch_id); !st) {
    c_.event(EventLevel::Error, "reference: " + st.message());
  } else {
    c_.event(EventLevel::Info, "reference: epoch " + std::to_string(epoch_id) + " set from the console");
    if (auto g = steps_.reference.submit_geometry(c_, true); !g) c_.event(EventLevel::Error, "reference: " + g.message());
  }
}

void CycleControl::config_changed(const firmware::config::Config& config) {
  auto& cfg = c_.config;
  cfg.schedule_interval_s = config.schedule_interval_s;
  cfg.station_tolerance_mm = config.station_tolerance_mm;
  cfg.control_points = config.control_points;
  c_.station.points.reserve(cfg.control_points.size());
  cfg.alarm_dh_limit_mm = config.alarm_dh_limit_mm;
  cfg.alarm_significance = config.alarm_significance;
}

}  // namespace firmware::cycle
