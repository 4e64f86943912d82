#pragma once
// EpochCycle: the appliance's measurement cycle as an explicit state machine
// (firmware/cycle/cycle_state.hpp), one function per step, each with a timeout
// (cycle_config.hpp):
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
// It also answers the console (firmware::console::ApplianceControl); between steps the
// owner's between_steps hook (e.g. ConsoleServer::poll_once) runs.
// Buffers (image, scan, result, result rows) are reserved in start() from the capacities.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/common/deadline.hpp"
#include "core/config/config.hpp"
#include "core/common/path_buffer.hpp"
#include "core/io/epoch_bundle.hpp"
#include "core/io/epoch_meta_reader.hpp"
#include "core/io/image_file.hpp"
#include "core/io/point_cloud.hpp"
#include "core/pipeline/epoch_processor.hpp"
#include "core/report/deflection_plot.hpp"
#include "core/wire/epoch_record.hpp"
#include "firmware/console/appliance_control.hpp"
#include "firmware/cycle/cycle_config.hpp"
#include "firmware/cycle/cycle_devices.hpp"
#include "firmware/cycle/cycle_state.hpp"
#include "firmware/cycle/image_download.hpp"
#include "firmware/storage/raw_ring.hpp"
#include "firmware/storage/storage.hpp"

namespace firmware::cycle {

enum class CycleError {
  Config,     // bad capacities / devices missing
  Storage,    // the database or the raw ring failed
  Reference,  // the configured reference epoch cannot be loaded
};

// One epoch as the cycle stored it (the row of the epochs table plus what the demo prints).
struct StoredEpoch {
  storage::EpochRecord record;
  int significant = 0;      // significant points beyond dh_limit_mm
  double max_abs_dh_mm = 0;
  bool reference = false;   // this epoch became the reference
  bool remeasured = false;
};

class EpochCycle final : public console::ApplianceControl {
 public:
  EpochCycle(const core::config::Config& config, CycleDevices devices, storage::Storage& db,
             storage::RawRing& ring, const std::filesystem::path& data_dir, CycleSettings timeouts = {});
  ~EpochCycle() override;

  // Reserves every buffer, loads the reference epoch (storage setting, else config).
  core::Status<CycleError> start();
  // One epoch through every step; never fails as a whole (failures are in the record).
  const StoredEpoch& run_epoch_now();
  // Sleeps on the schedule clock until the next epoch is due.
  void sleep_until_next();
  void set_between_steps(std::function<void()> f) { between_steps_ = std::move(f); }
  // Told the name of each step as it starts, "raw files" before the raw data is written
  // and "committed <id>" once the epoch is durable (rgbdmon run prints them with
  // RGBDMON_TRACE=1: the power-loss test kills the appliance at these marks).
  void set_trace(std::function<void(const char*)> f) { trace_ = std::move(f); }
  // The step limits, retries and alarm support from the next step on (start() reserved the
  // buffers already).
  void set_settings(const CycleSettings& s) { t_ = s; }
  // Wall time of schedule clock zero (ISO 8601 UTC times of the epochs count from it).
  void set_time_base(std::int64_t unix_seconds) { time_base_s_ = unix_seconds; }
  // The appliance's time (UTC ms): the time base plus the schedule clock (simulated on the
  // sim board). Records are stamped and the uplink is serviced in this time.
  std::int64_t now_ms() const;

  CycleState state() const { return state_; }
  const StoredEpoch& last() const { return last_; }
  const core::pipeline::EpochResult& last_result() const { return result_; }
  std::int64_t reference_epoch() const { return reference_id_; }
  std::int64_t epochs_run() const { return epochs_run_; }

  // ApplianceControl
  console::ApplianceStatus status() override;
  core::Result<console::EpochOutcome, console::ControlError> run_epoch() override;
  core::Result<std::vector<console::LvdtValue>, console::ControlError> read_lvdt() override;
  core::Result<console::InstrumentInfo, console::ControlError> ping_instrument() override;
  core::Result<console::StationCheckReport, console::ControlError> check_station() override;
  std::vector<console::SelfTestItem> self_test() override;
  void reference_changed(std::int64_t epoch_id) override;
  void config_changed(const core::config::Config& config) override;

 private:
  using Step = core::Status<console::ControlError>;
  // The steps, one per state.
  Step wake();
  Step power_on();
  Step wait_instrument();
  Step station_check();
  Step acquire();
  Step read_sensor();
  Step process();
  Step evaluate_alarm();
  Step persist();
  Step queue();
  Step power_down();

  Step enter(CycleState s);  // runs the step of s (with the between-steps hook first)
  Step run_step(CycleState s);
  void record_event(const char* level, std::string_view message);
  void iso_time(std::string& out) const;
  Step measure_control_points();  // into station_
  Step set_atmosphere();          // the configured temperature and pressure, if the instrument corrects
  Step load_bundle(std::string_view dir);
  Step load_reference(std::int64_t id);
  void count_alarm_candidates();
  // The summary becomes "failed" with the reason (appended to an earlier one).
  void mark_failed(const std::string& reason);
  // After a failed persist: the stored epoch becomes "failed" with the reason.
  void fail_stored_epoch(const std::string& reason);
  // After persist ran out of time: its transaction rolled back, the raw files and reports
  // removed, the epoch stored again as a failed row (no results) and the event recorded.
  void discard_epoch(const std::string& reason);
  void drop_bundle();  // removes the taken bundle from the import store
  // After a failed image download: takes and drops this epoch's scan export (waiting up to
  // the acquire limit), so the next epoch pairs its own image and scan.
  void drop_unpaired_export();
  // The end of persist + queue: commits them, then sends a confirmed alarm.
  void commit_epoch(bool in_transaction);
  // The reference's geometry (features' ids, pixels, world positions and a thumbnail of
  // grey_, which holds the reference image) to the uplink: queued when `queue`, else kept
  // for the office's requests. Runs when a reference is set or loaded, never per epoch.
  Step submit_geometry(bool queue);

  core::config::Config config_;
  CycleDevices dev_;
  storage::Storage& db_;
  storage::RawRing& ring_;
  std::filesystem::path data_dir_;
  CycleSettings t_;
  hal::clock::TimePoint step_start_{};  // of the running step, on the step clock
  core::Deadline persist_deadline_;     // the persist step's (Storage::set_deadline points at it)
  std::function<void()> between_steps_;
  std::function<void(const char*)> trace_;

  CycleState state_ = CycleState::Sleeping;
  std::int64_t epochs_run_ = 0;
  std::int64_t time_base_s_ = 0;
  hal::clock::TimePoint next_due_{};
  bool power_cycle_next_ = false;  // the instrument stopped answering: cycle its power
  std::int64_t reference_id_ = 0;

  core::pipeline::ProcessorConfig proc_cfg_;
  std::unique_ptr<core::pipeline::EpochProcessor> processor_;
  core::io::EpochMeta meta_;  // its paths stay empty: the files are meta_reader_'s
  core::io::EpochMetaReader meta_reader_;
  storage::EventRecord event_;  // its strings reserved in start(): an event costs no allocation
  core::io::GreyImageReader image_reader_;
  cv::Mat grey_;
  core::io::PointCloud cloud_;
  core::PathBuffer bundle_;  // the bundle taken this epoch (in the import store)
  ImageDownload download_;   // the image fetched from the instrument (GeoCOM FTR), if it keeps it
  std::array<std::optional<double>, hal::lvdt::kMaxChannels> lvdt_mm_{};  // per channel of dev_.lvdt
  core::pipeline::EpochResult result_;
  bool processed_ = false;
  std::vector<storage::ResultRow> rows_;
  core::wire::EpochSummary wire_summary_;
  core::BoundedVector<core::pipeline::ReferenceFeature> ref_features_;  // reserved in start()
  std::vector<core::wire::ReferencePoint> wire_geometry_;
  std::vector<std::uint8_t> thumbnail_;
  core::report::DeflectionProfile previous_profile_;  // the previous epoch's faint line
  std::vector<core::wire::PointDisplacement> wire_points_;
  console::StationCheckReport station_;  // the last station check
  double station_residual_mm_ = 0;
  std::string last_epoch_time_;  // of the newest stored epoch (a clock that went back shows)
  StoredEpoch last_;
};

}  // namespace firmware::cycle
