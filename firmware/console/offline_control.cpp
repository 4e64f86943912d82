#include "firmware/console/offline_control.hpp"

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
  std::error_code ec;
  if (const auto space = std::filesystem::space(data_dir_, ec); !data_dir_.empty() && !ec) {
    s.disk_free_bytes = space.available;
    s.disk_total_bytes = space.capacity;
  }
  return s;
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
