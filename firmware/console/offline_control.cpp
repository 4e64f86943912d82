#include "firmware/console/offline_control.hpp"

#include "core/common/iso_time.hpp"
#include "firmware/storage/storage.hpp"
#include "firmware/uplink/outbox.hpp"
#include "hal/clock/clock_sync.hpp"

namespace firmware::console {

core::Error<ControlError> OfflineControl::offline() const {
  const std::string wake = next_wake();
  if (wake.empty())
    return core::fail(ControlError::Unavailable,
                      "the epoch cycle is not running in this console; attach to the running appliance "
                      "(rgbdmon console --attach SOCKET)");
  return core::fail(ControlError::Unavailable,
                    "the epoch cycle is between wakes; the next wake is at " + wake +
                        " (RTC wake alarm); while it runs, rgbdmon console --attach SOCKET reaches it");
}

ApplianceStatus OfflineControl::status() {
  ApplianceStatus s;
  s.next_epoch_time = next_wake();
  s.state = s.next_epoch_time.empty() ? "offline (console only, no epoch cycle)"
                                      : "between wakes (console only, no epoch cycle)";
  s.clock_sync = hal::clock::kernel_clock_sync();
  s.uplink = "not running in this console";
  outbox(s);
  std::error_code ec;
  if (const auto space = std::filesystem::space(data_dir_, ec); !data_dir_.empty() && !ec) {
    s.disk_free_bytes = space.available;
    s.disk_total_bytes = space.capacity;
  }
  return s;
}
// The outbox the cycle left in the data directory's database, read-only: nothing is
// created or written and no lock is kept, so the next wake finds the database as it was.
void OfflineControl::outbox(ApplianceStatus& s) const {
  if (data_dir_.empty()) return;
  const auto db = data_dir_ / storage::Storage::kFileName;
  std::error_code ec;
  if (!std::filesystem::exists(db, ec)) {
    s.last_delivery = "no database yet";
    return;
  }
  const auto snap = uplink::Outbox::peek(db.string(), kBusyMs);
  if (!snap) {
    s.last_delivery = snap.code() == uplink::UplinkError::Busy ? "unknown: the database is busy (a wake writes it)"
                                                               : "unknown: " + snap.message();
    return;
  }
  s.outbox_depth = snap->depth;
  s.last_delivery = snap->last_delivery_ms ? core::iso_utc(snap->last_delivery_ms / 1000).text : std::string("never");
}

core::Result<EpochOutcome, ControlError> OfflineControl::run_epoch() { return offline(); }
core::Result<std::vector<LvdtValue>, ControlError> OfflineControl::read_lvdt() { return offline(); }
core::Result<InstrumentInfo, ControlError> OfflineControl::ping_instrument() { return offline(); }
core::Result<StationCheckReport, ControlError> OfflineControl::check_station() { return offline(); }
std::vector<SelfTestItem> OfflineControl::self_test() {
  const std::string wake = next_wake();
  return {{"devices", false,
           "not checked: the epoch cycle is not running in this console" +
               (wake.empty() ? std::string() : "; next wake at " + wake)}};
}

}  // namespace firmware::console
