#pragma once
// EpochCycle: the appliance's measurement cycle as an explicit state machine
// (firmware/cycle/cycle_state.hpp) that sequences the steps, one class each (*_step.hpp),
// on one shared StepContext, each with a timeout (cycle_config.hpp):
//   wake -> power on (GPIO instrument_power) -> wait for the instrument (ping, retries)
//   -> station check (control points vs. known coordinates; beyond tolerance_mm the epoch
//   is flagged and not processed) -> image + scan (take_image; the instrument exports a
//   bundle that the importer takes) -> LVDT -> process against the reference epoch
//   (core::pipeline::EpochProcessor; the first good epoch becomes the reference when none is
//   set) -> alarm (significant displacements beyond dh_limit_mm, at least alarm_min_points of
//   them, are re-measured once; if they are
//   confirmed the alarm output goes on) -> persist (storage: epoch, results, raw files in
//   the RawRing) -> queue (uplink) -> power down -> sleep until the next scheduled epoch.
// Queue: the summary and the points go to the uplink's outbox (core/wire rgbdmon/1); a
// confirmed alarm is sent at once (Uplink::service), other records on the uplink's schedule.
// Persist and queue are one SQLite transaction (the outbox on the storage's connection): a
// power cut leaves the whole epoch or nothing of it; start() removes the raw files of an
// epoch that never committed.
// A failing step is recorded in storage's events table as "<step>: <reason>", the epoch is
// stored as failed (or flagged), the instrument is powered down and the next epoch starts
// afresh; after an instrument timeout the next wake power-cycles it. A failing persist
// (raw quota, disk full) marks the already stored epoch failed; the taken bundle is removed
// from the import store in every case.
// Time limits (CycleSettings, on the step clock): the instrument's steps carry deadlines;
// processing is cut short by a core::Deadline (core::pipeline::EpochProcessor checks it
// between its stages and in its loops: "process: time limit <ms> ms reached ..."); persist
// interrupts SQLite (Storage::set_deadline) and stops the raw-file copy once its limit has
// passed, then rolls the whole transaction back, removes the epoch's raw files and reports
// and stores the epoch again as a failed row of its own ("persist: time limit ..."; on
// stderr when even that fails). Wake waits on nothing (GPIO writes and reads, the board's
// on_wake hook) and is checked after it ran. An epoch time before the previous epoch's (the wall
// clock was set back before start-up) is a warning event.
// The console is answered by control() (CycleControl, firmware::console::ApplianceControl);
// between steps the owner's between_steps hook (e.g. ConsoleServer::poll_once) runs.
// Records leave through the RecordMapper (storage rows, uplink records); a failed persist
// is undone by EpochRollback. Buffers (image, scan, result, result rows) are reserved in
// start() from the capacities.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "core/common/result.hpp"
#include "firmware/config/config.hpp"
#include "firmware/cycle/acquire_step.hpp"
#include "firmware/cycle/alarm_step.hpp"
#include "firmware/cycle/bundle_loader.hpp"
#include "firmware/cycle/cycle_config.hpp"
#include "firmware/cycle/cycle_control.hpp"
#include "firmware/cycle/cycle_devices.hpp"
#include "firmware/cycle/cycle_state.hpp"
#include "firmware/cycle/epoch_rollback.hpp"
#include "firmware/cycle/lvdt_step.hpp"
#include "firmware/cycle/persist_step.hpp"
#include "firmware/cycle/power_step.hpp"
#include "firmware/cycle/process_step.hpp"
#include "firmware/cycle/queue_step.hpp"
#include "firmware/cycle/record_mapper.hpp"
#include "firmware/cycle/reference_step.hpp"
#include "firmware/cycle/station_check_step.hpp"
#include "firmware/cycle/step_context.hpp"
#include "firmware/cycle/step_runner.hpp"
#include "firmware/cycle/stored_epoch.hpp"
#include "firmware/cycle/wait_instrument_step.hpp"
#include "firmware/cycle/wake_step.hpp"
#include "firmware/storage/raw_ring.hpp"
#include "firmware/storage/storage.hpp"

namespace firmware::cycle {

enum class CycleError {
  Config,     // bad capacities / devices missing
  Storage,    // the database or the raw ring failed
  Reference,  // the configured reference epoch cannot be loaded
};

class EpochCycle final : private StepRunner {
 public:
  EpochCycle(const firmware::config::Config& config, CycleDevices devices, storage::Storage& db,
             storage::RawRing& ring, const std::filesystem::path& data_dir, CycleSettings timeouts = {});
  ~EpochCycle();

  // Reserves every buffer, loads the reference epoch (storage setting, else config).
  core::Status<CycleError> start();
  // One epoch through every step; never fails as a whole (failures are in the record).
  const StoredEpoch& run_epoch_now();
  // Sleeps on the schedule clock until the next epoch is due.
  void sleep_until_next();
  void set_between_steps(std::function<void()> f) { c_.between_steps = std::move(f); }
  // Told the name of each step as it starts, "raw files" before the raw data is written
  // and "committed <id>" once the epoch is durable (rgbdmon run prints them with
  // RGBDMON_TRACE=1: the power-loss test kills the appliance at these marks).
  void set_trace(std::function<void(const char*)> f) { c_.trace = std::move(f); }
  // Told the progress of a long step (image and scan, process) at most once per
  // CycleSettings::progress while it runs.
  void set_progress(std::function<void(const Progress&)> f) { c_.progress_sink = std::move(f); }
  // Asks the running epoch to stop: the step running now stops at its next check (the
  // import wait, the pipeline's stages and loops), the steps after it are not run, and the
  // epoch is stored as cancelled (reason "<step>: cancelled"); persist, queue and power
  // down run as for a failed epoch. The next epoch runs as scheduled. Async-signal-safe
  // (one atomic store): Ctrl-C on rgbdmon run calls it. Without a running epoch it does
  // nothing.
  void cancel() { c_.cancel.store(true, std::memory_order_relaxed); }
  // The step limits, retries and alarm support from the next step on (start() reserved the
  // buffers already).
  void set_settings(const CycleSettings& s) { c_.settings = s; }
  // Wall time of schedule clock zero (ISO 8601 UTC times of the epochs count from it).
  void set_time_base(std::int64_t unix_seconds) { c_.time_base_s = unix_seconds; }
  // The appliance's time (UTC ms): the time base plus the schedule clock (simulated on the
  // sim board). Records are stamped and the uplink is serviced in this time.
  std::int64_t now_ms() const { return c_.now_s() * 1000; }

  CycleState state() const { return c_.state; }
  const StoredEpoch& last() const { return c_.last; }
  const core::pipeline::EpochResult& last_result() const { return c_.result; }
  std::int64_t reference_epoch() const { return c_.reference_id; }
  std::int64_t epochs_run() const { return c_.epochs_run; }

  // The console's side (what rgbdmon run gives the console server).
  console::ApplianceControl& control() { return control_; }
  // The same calls on the cycle itself (the owner's and the tests').
  console::ApplianceStatus status() { return control_.status(); }
  auto run_epoch() { return control_.run_epoch(); }
  auto read_lvdt() { return control_.read_lvdt(); }
  auto ping_instrument() { return control_.ping_instrument(); }
  auto check_station() { return control_.check_station(); }
  auto self_test() { return control_.self_test(); }
  void reference_changed(std::int64_t epoch_id) { control_.reference_changed(epoch_id); }
  void config_changed(const firmware::config::Config& config) { control_.config_changed(config); }

 private:
  // StepRunner: runs the step of s (with the between-steps hook and the watchdog first, the
  // trace mark, the limit checked after it).
  StepStatus enter(CycleState s) override;
  StepStatus run_step(CycleState s);
  // The end of persist + queue: commits them, then sends a confirmed alarm.
  void commit_epoch(bool in_transaction);

  StepContext c_;
  BundleLoader loader_;
  RecordMapper mapper_;
  WakeStep wake_;
  PowerStep power_;
  WaitInstrumentStep wait_instrument_;
  StationCheckStep station_check_;
  AcquireStep acquire_{loader_};
  LvdtStep lvdt_;
  ProcessStep process_;
  AlarmStep alarm_;
  PersistStep persist_{mapper_};
  EpochRollback rollback_;
  ReferenceStep reference_{loader_, mapper_};
  QueueStep queue_{mapper_, reference_};
  CycleControl control_{*this, c_, {power_, lvdt_, station_check_, reference_}};
};

}  // namespace firmware::cycle
