#pragma once
// ApplianceControl for a console that runs without the epoch cycle in its process
// (`rgbdmon console --tty ...`; on the BeagleBone between two wakes, as the cycle runs as a
// one-shot per epoch): device and cycle commands say so, when the next wake is (the RTC
// wake alarm, if the caller can tell) and that during a wake `rgbdmon console --attach`
// reaches the running cycle. Its `status` knows the kernel clock's sync state, the data
// directory's free space and, read-only from its database, the outbox's depth and last
// delivery (a database busy for more than kBusyMs says so); the uplink's state, watchdog
// and supply are the cycle's (shown as "-").
#include <filesystem>
#include <functional>
#include <string>

#include "firmware/console/appliance_control.hpp"

namespace firmware::console {

class OfflineControl final : public ApplianceControl {
 public:
  // next_wake: the next wake as ISO 8601 UTC, "" = not known (none = never asked);
  // data_dir: the data directory, whose file system's free space `status` shows ("" = none).
  explicit OfflineControl(std::function<std::string()> next_wake = {}, std::filesystem::path data_dir = {})
      : next_wake_(std::move(next_wake)), data_dir_(std::move(data_dir)) {}

  ApplianceStatus status() override;
  core::Result<EpochOutcome, ControlError> run_epoch() override;
  core::Result<std::vector<LvdtValue>, ControlError> read_lvdt() override;
  core::Result<InstrumentInfo, ControlError> ping_instrument() override;
  core::Result<StationCheckReport, ControlError> check_station() override;
  std::vector<SelfTestItem> self_test() override;
  void reference_changed(std::int64_t) override {}
  void config_changed(const firmware::config::Config&) override {}

 private:
  std::string next_wake() const { return next_wake_ ? next_wake_() : std::string(); }
  core::Error<ControlError> offline() const;
  void outbox(ApplianceStatus& s) const;
  static constexpr int kBusyMs = 200;  // how long status waits for a writing wake

  std::function<std::string()> next_wake_;
  std::filesystem::path data_dir_;
};

}  // namespace firmware::console
