// The handlers of ConsoleSession's commands (the table is in console_session.cpp).
#include <time.h>

#include <cmath>

#include "core/common/strings.hpp"
#include "firmware/config/config_loader.hpp"
#include "firmware/console/console_session.hpp"
#include "firmware/console/version_text.hpp"

namespace firmware::console {

using core::strprintf;
using core::console::PinGuard;

namespace {

// A positive decimal number of at most 15 digits, else an error line and false.
bool parse_number(std::string_view s, const char* what, std::int64_t max, std::int64_t& out,
                  core::console::TextOut& o) {
  std::int64_t v = 0;
  bool ok = !s.empty() && s.size() <= 15;
  for (char c : s) {
    if (c < '0' || c > '9') ok = false;
    else v = v * 10 + (c - '0');
  }
  if (!ok || v < 1 || v > max) {
    o.error(strprintf("'%.*s' is not %s (a number 1 .. %lld)", int(s.size()), s.data(), what, (long long)max));
    return false;
  }
  out = v;
  return true;
}

std::string opt_mm(const std::optional<double>& v, const char* fmt = "%.2f") {
  return v ? strprintf(fmt, *v) : std::string("-");
}

const char* control_error_name(ControlError e) {
  switch (e) {
    case ControlError::Unavailable: return "unavailable";
    case ControlError::Busy: return "busy";
    case ControlError::Timeout: return "timeout";
    case ControlError::Device: return "device error";
    case ControlError::Failed: return "failed";
  }
  return "?";
}

template <class R>
bool control_ok(const R& r, const char* what, core::console::TextOut& o) {
  if (r) return true;
  o.error(strprintf("%s: %s: %s", what, control_error_name(r.code()), r.message().c_str()));
  return false;
}

}  // namespace

namespace {

// "3 d 04:12:05" (days only when there are some)
std::string status_duration(std::int64_t s) {
  if (s < 0) s = 0;
  const long long d = s / 86400, h = s / 3600 % 24, m = s / 60 % 60, sec = s % 60;
  return d ? strprintf("%lld d %02lld:%02lld:%02lld", d, h, m, sec) : strprintf("%02lld:%02lld:%02lld", h, m, sec);
}

}  // namespace

// Everything a technician asks first (issue 15 item 3); one field per line, every value
// short enough for column 22 of 80 (a longer one, such as an uplink error, wraps at a space).
void ConsoleSession::status(const Tokens&, TextOut& o) {
  const auto& c = s_.config.config();
  const ApplianceStatus st = s_.control.status();
  const auto text = [](const std::string& v) { return v.empty() ? std::string("-") : v; };
  o.field("appliance", c.appliance_id);
  o.field("version", version_text());
  o.field("state", st.state);
  timespec boot{};
  const std::string system_up =
      ::clock_gettime(CLOCK_BOOTTIME, &boot) == 0 ? "system " + status_duration(boot.tv_sec) : "system -";
  o.field("uptime", system_up + (st.cycle_uptime_s ? ", cycle " + status_duration(*st.cycle_uptime_s)
                                                   : std::string(", no epoch cycle")));
  o.field("time", s_.now_iso());
  o.field("clock", text(st.clock_sync));
  // The newest stored epoch (the cycle's last one, or the last before this console started).
  const auto newest = s_.storage.recent_epochs(1, epochs_);
  const storage::EpochRecord* last = newest && !epochs_.empty() ? &epochs_.front() : nullptr;
  if (!newest) o.field("last epoch", "error: " + newest.message());
  else if (last) o.field("last epoch", strprintf("%lld, %s, %s", (long long)last->id, last->time.c_str(), last->status.c_str()));
  else o.field("last epoch", st.last_epoch ? std::to_string(*st.last_epoch) : "none yet");
  o.field("next epoch", st.next_epoch_time.empty() ? "-" : st.next_epoch_time);
  o.field("schedule", strprintf("every %lld s", (long long)c.schedule_interval_s));
  auto ref = s_.storage.reference();
  o.field("reference epoch", !ref ? "error: " + ref.message() : *ref ? std::to_string(*ref) : "none set");
  auto n = s_.storage.epoch_count();
  o.field("epochs stored", n ? std::to_string(*n) : "error: " + n.message());
  o.field("station check", text(st.station_check));
  if (!st.alarm.empty()) o.field("alarm", st.alarm);
  else if (last) o.field("alarm", strprintf("%s at the last epoch (%lld)", last->alarm ? "ALARM" : "clear", (long long)last->id));
  else o.field("alarm", "-");
  o.field("uplink", text(st.uplink));
  o.field("outbox", st.outbox_depth ? strprintf("%lld records waiting", (long long)*st.outbox_depth) : "-");
  o.field("last delivery", text(st.last_delivery));
  if (st.disk_free_bytes && st.disk_total_bytes && *st.disk_total_bytes)
    o.field("disk free", strprintf("%.1f of %.1f GB (%.0f %%)", double(*st.disk_free_bytes) / 1e9,
                                   double(*st.disk_total_bytes) / 1e9,
                                   100.0 * double(*st.disk_free_bytes) / double(*st.disk_total_bytes)));
  else
    o.field("disk free", "-");
  if (s_.ring)
    o.field("raw ring", strprintf("%.1f of %.0f MB, %zu epochs", double(s_.ring->used_bytes()) / 1048576.0,
                                  double(s_.ring->quota_bytes()) / 1048576.0, s_.ring->epoch_count()));
  else
    o.field("raw ring", "-");
  o.field("watchdog", text(st.watchdog));
  o.field("supply", text(st.supply));
  const long long locked = s_.pins.retry_in_ms();
  o.field("login", logged_in_ ? "logged in"
                   : locked   ? strprintf("locked for %lld s (too many wrong PINs)", (locked + 999) / 1000)
                              : "not logged in");
}

void ConsoleSession::epoch_run(const Tokens&, TextOut& o) {
  auto r = s_.control.run_epoch();
  if (!control_ok(r, "epoch run", o)) return;
  o.linef("epoch %lld done: %s", (long long)r->epoch_id, r->summary.c_str());
  event("info", strprintf("epoch %lld run from the console", (long long)r->epoch_id));
}

void ConsoleSession::epoch_cancel(const Tokens&, TextOut& o) {
  auto r = s_.control.cancel_epoch();
  if (!control_ok(r, "epoch cancel", o)) return;
  o.linef("cancelling the epoch in step %s: it is stored as cancelled", r->c_str());
  event("info", "epoch cancelled from the console in step " + *r);
}

void ConsoleSession::epoch_list(const Tokens& a, TextOut& o) {
  std::int64_t n = 10;
  if (a.size() == 1 && !parse_number(a[0], "a count", 200, n, o)) return;
  if (auto st = s_.storage.recent_epochs(size_t(n), epochs_); !st) return o.error(st.message());
  if (epochs_.empty()) return o.line("no epochs yet (epoch run measures one)");
  const auto ref = s_.storage.reference();
  o.line("      id  time                  status   feat  mean dh   max dh  lvdt mm  alarm");
  for (const auto& e : epochs_)
    o.linef("%c%7lld  %-20.20s  %-7.7s %5lld  %7s  %7s  %7s  %s", ref && *ref == e.id ? 'R' : ' ', (long long)e.id,
            e.time.c_str(), e.status.c_str(), (long long)e.features, opt_mm(e.mean_dh_mm).c_str(),
            opt_mm(e.max_dh_mm).c_str(), opt_mm(e.lvdt_mm, "%.3f").c_str(),
            e.alarm ? "ALARM" : e.significant ? "sig" : "-");
}

void ConsoleSession::epoch_show(const Tokens& a, TextOut& o) {
  std::int64_t id = 0;
  if (!parse_number(a[0], "an epoch id", std::int64_t(999999999999999), id, o)) return;
  auto e = s_.storage.epoch(id);
  if (!e) return o.error(e.message() + " (see 'epoch list')");
  const auto ref = s_.storage.reference();
  o.field("epoch", std::to_string(e->id) + (ref && *ref == id ? " (reference)" : ""));
  o.field("time", e->time);
  o.field("status", e->status);
  if (!e->reason.empty()) o.field("reason", e->reason);
  o.field("features", std::to_string(e->features));
  o.field("mean dh", opt_mm(e->mean_dh_mm) + " mm");
  o.field("max dh", opt_mm(e->max_dh_mm) + " mm");
  o.field("lvdt", opt_mm(e->lvdt_mm, "%.3f") + " mm");
  o.field("significant", e->significant ? "yes" : "no");
  o.field("alarm", e->alarm ? "YES" : "no");
  auto count = s_.storage.result_count(id);
  if (count && *count > 0 && s_.storage.largest_results(id, 5, rows_)) {
    o.linef("  largest of %lld results:", (long long)*count);
    o.line("     feature      dx mm      dy mm      dh mm   sigma dh");
    for (const auto& r : rows_)
      o.linef("  %10lld %10.2f %10.2f %10.2f %10.2f", (long long)r.feature_id, r.dx_mm, r.dy_mm, r.dh_mm,
              r.sigma_dh_mm);
  }
  if (s_.ring) {
    if (auto st = s_.ring->files(id, files_); !st) return o.error(st.message());
    std::string list;
    for (const auto& f : files_) list += (list.empty() ? "" : " ") + f;
    o.field("raw files", list.empty() ? "none (evicted or never stored)" : list);
  }
}

void ConsoleSession::reference_set(const Tokens& a, TextOut& o) {
  std::int64_t id = 0;
  if (!parse_number(a[0], "an epoch id", std::int64_t(999999999999999), id, o)) return;
  if (s_.ring && !s_.ring->has(id)) {
    auto e = s_.storage.epoch(id);
    return o.error(e ? strprintf("epoch %lld has no raw files left (evicted or never stored); pick another", (long long)id)
                     : e.message() + " (see 'epoch list')");
  }
  if (auto st = s_.storage.set_reference(id); !st) return o.error(st.message());
  if (s_.ring) s_.ring->protect(id);
  s_.control.reference_changed(id);
  event("info", strprintf("reference epoch set to %lld", (long long)id));
  o.linef("reference epoch is now %lld; later results are relative to it", (long long)id);
}

void ConsoleSession::lvdt_read(const Tokens&, TextOut& o) {
  auto r = s_.control.read_lvdt();
  if (!control_ok(r, "lvdt read", o)) return;
  if (r->empty()) return o.line("no LVDT configured");
  for (const auto& v : *r)
    o.field(v.id, v.mm && v.state == LvdtState::Ok ? strprintf("%.3f mm", *v.mm) : v.state_text());
}

void ConsoleSession::instrument_ping(const Tokens&, TextOut& o) {
  auto r = s_.control.ping_instrument();
  if (!control_ok(r, "instrument ping", o)) return;
  o.linef("instrument answered: %s, firmware %s, round trip %.0f ms", r->model.c_str(), r->firmware.c_str(),
          r->round_trip_ms);
}

void ConsoleSession::station_check(const Tokens&, TextOut& o) {
  auto r = s_.control.check_station();
  if (!control_ok(r, "station check", o)) return;
  for (const auto& p : r->points)
    o.field(p.name, strprintf("%8.2f mm  %s", p.deviation_mm, p.ok ? "ok" : "BEYOND TOLERANCE"));
  o.linef(r->ok ? "station ok (tolerance %.2f mm)" : "STATION MOVED: beyond the tolerance of %.2f mm",
          r->tolerance_mm);
}

void ConsoleSession::config_show(const Tokens& a, TextOut& o) {
  const std::string prefix = a.size() == 1 ? std::string(a[0]) + "." : "";
  bool any = false;
  for (const auto& l : firmware::config::render_config(s_.config.config()))
    if (l.compare(0, prefix.size(), prefix) == 0) {
      o.line(l);
      any = true;
    }
  if (!any) o.error("no section '" + std::string(a[0]) + "' (see 'config show')");
}

void ConsoleSession::config_set(const Tokens& a, TextOut& o) {
  if (auto st = s_.config.set(a[0], a[1]); !st) return o.error(st.message());
  s_.control.config_changed(s_.config.config());
  const std::string what = std::string(a[0]) + " = " + std::string(a[1]);
  event("info", "config set " + what);
  o.line(what);
  o.line("saved to " + s_.config.site_file().string() +
         " (devices and capacities take effect at the next start)");
}

void ConsoleSession::log(const Tokens& a, TextOut& o) {
  std::int64_t n = 20;
  if (a.size() == 1 && !parse_number(a[0], "a count", 200, n, o)) return;
  if (auto st = s_.storage.recent_events(size_t(n), events_); !st) return o.error(st.message());
  if (events_.empty()) return o.line("no events yet");
  for (const auto& e : events_)
    o.linef("%-20.20s %-5.5s %-8.8s %s", e.time.c_str(), e.level.c_str(), e.source.c_str(), e.message.c_str());
}

void ConsoleSession::selftest(const Tokens&, TextOut& o) {
  std::vector<SelfTestItem> items;
  auto qc = s_.storage.quick_check();
  items.push_back({"database", bool(qc), qc ? "quick_check ok" : qc.message()});
  auto jm = s_.storage.pragma("journal_mode");
  items.push_back({"journal", jm && *jm == "wal", jm ? "journal_mode " + *jm : jm.message()});
  if (s_.ring)
    items.push_back({"raw ring", s_.ring->used_bytes() <= s_.ring->quota_bytes(),
                     strprintf("%llu of %llu bytes", (unsigned long long)s_.ring->used_bytes(),
                               (unsigned long long)s_.ring->quota_bytes())});
  items.push_back({"pin", s_.pins.has_pin(), s_.pins.has_pin() ? "PIN set" : s_.pin_problem});
  for (auto& i : s_.control.self_test()) items.push_back(std::move(i));
  size_t failed = 0;
  for (const auto& i : items) {
    failed += !i.ok;
    o.linef("  %s  %-12s %s", i.ok ? "PASS" : "FAIL", i.name.c_str(), i.detail.c_str());
  }
  o.linef("selftest: %zu passed, %zu failed", items.size() - failed, failed);
}

void ConsoleSession::login(const Tokens& a, TextOut& o) {
  const PinGuard::Outcome r = s_.pins.check(a[0]);
  switch (r.verdict) {
    case PinGuard::Verdict::Accepted:
      logged_in_ = true;
      event("info", "login");
      return o.line("logged in");
    case PinGuard::Verdict::Rejected:
      event("warn", "wrong PIN");
      if (r.attempts_left > 0) return o.error(strprintf("wrong PIN (%d attempts left)", r.attempts_left));
      return o.error(strprintf("wrong PIN; login locked for %lld s", (long long)(r.retry_in_ms + 999) / 1000));
    case PinGuard::Verdict::LockedOut:
      return o.error(strprintf("too many wrong PINs: login locked for %lld s more",
                               (long long)(r.retry_in_ms + 999) / 1000));
    case PinGuard::Verdict::NoPin:
      return o.error("no PIN is set: " + (s_.pin_problem.empty() ? std::string("see rgbdmon console --set-pin")
                                                                 : s_.pin_problem));
  }
}

void ConsoleSession::logout(const Tokens&, TextOut& o) {
  logged_in_ = false;
  o.line("logged out");
}

}  // namespace firmware::console
