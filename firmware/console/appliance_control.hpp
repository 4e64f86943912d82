#pragma once
// What the console asks of the running appliance: the commands that need the instrument,
// the LVDT or the epoch cycle call this interface. The epoch cycle implements it; the
// console alone (no cycle in the process) uses OfflineControl; tests use a fake.
// Calls are made from the console server's thread and may block up to the step timeouts.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "firmware/config/config.hpp"
#include "firmware/console/lvdt_state.hpp"

namespace firmware::console {

enum class ControlError {
  Unavailable,  // no epoch cycle in this process / device not configured
  Busy,         // an epoch is being measured right now
  Timeout,      // the device did not answer in time
  Device,       // the device answered with an error (message has it)
  Failed,       // the step ran and failed (message has the reason)
};

// What `status` shows of the appliance (ConsoleSession::status renders it; the version,
// system uptime, reference, stored epochs and raw ring it finds itself). A text left empty
// or an absent value is shown as "-" (not known in this process).
struct ApplianceStatus {
  std::string state;                     // "sleeping", "measuring", "offline" ...
  std::optional<std::int64_t> last_epoch;
  std::string next_epoch_time;           // ISO 8601 UTC, "" = not scheduled
  std::optional<std::int64_t> cycle_uptime_s;  // since the epoch cycle started
  std::string clock_sync;                // "synchronized (max error 3.1 ms)", "simulated" ...
  std::string station_check;             // the last one since start-up: "ok, max 0.8 of 3.0 mm"
  std::string alarm;                     // "ALARM (epoch 7)", "clear" (alarm output)
  std::string uplink;                    // "not configured", "ok", "failing (3 in a row): why"
  std::optional<std::int64_t> outbox_depth;  // records waiting in the outbox
  std::string last_delivery;             // ISO 8601 UTC, "never (since start-up)"
  std::optional<std::uint64_t> disk_free_bytes, disk_total_bytes;  // the data directory's file system
  std::string watchdog;                  // "kicked at every step, 60 s timeout", "none"
  std::string supply;                    // the board's supply voltage or battery, "none"
};

struct EpochOutcome {
  std::int64_t epoch_id = 0;
  std::string summary;  // one line: features, max dh, alarm ...
};

struct LvdtValue {
  std::string id;
  std::optional<double> mm;             // present only when the state is Ok
  LvdtState state = LvdtState::Error;
  std::string detail;                   // Timeout and Error: the driver's message
  // "ok", "no probe", "timeout: <detail>" ...: what the console shows for the state.
  std::string state_text() const { return detail.empty() ? to_string(state) : to_string(state) + (": " + detail); }
};

struct InstrumentInfo {
  std::string model;
  std::string firmware;
  double round_trip_ms = 0;
};

struct ControlPointCheck {
  std::string name;
  double deviation_mm = 0;  // measured vs. known position, 3D
  bool ok = false;
};

struct StationCheckReport {
  std::vector<ControlPointCheck> points;
  double tolerance_mm = 0;
  bool ok = false;
};

struct SelfTestItem {
  std::string name;
  bool ok = false;
  std::string detail;
};

class ApplianceControl {
 public:
  virtual ~ApplianceControl() = default;

  virtual ApplianceStatus status() = 0;
  virtual core::Result<EpochOutcome, ControlError> run_epoch() = 0;
  virtual core::Result<std::vector<LvdtValue>, ControlError> read_lvdt() = 0;
  virtual core::Result<InstrumentInfo, ControlError> ping_instrument() = 0;
  virtual core::Result<StationCheckReport, ControlError> check_station() = 0;
  virtual std::vector<SelfTestItem> self_test() = 0;  // the devices' checks
  // Told after the console changed the reference epoch or the configuration.
  virtual void reference_changed(std::int64_t epoch_id) = 0;
  virtual void config_changed(const firmware::config::Config& config) = 0;
  // Asks the epoch being measured to stop (stored as cancelled; the next one runs as
  // scheduled); says the step it was in. Unavailable without an epoch cycle or a running
  // epoch. Called from the console server while the epoch runs (its progress hook).
  virtual core::Result<std::string, ControlError> cancel_epoch() {
    return core::fail(ControlError::Unavailable, "no epoch cycle runs in this process");
  }
};

}  // namespace firmware::console
