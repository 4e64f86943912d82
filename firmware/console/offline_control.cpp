#include "firmware/console/offline_control.hpp"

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
  const std::string wake = next_wake();
  if (wake.empty()) return {"offline (console only, no epoch cycle)", std::nullopt, ""};
  return {"between wakes (console only, no epoch cycle)", std::nullopt, wake};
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
