#pragma once
// StepContext: the state the epoch cycle's steps share, one struct they get by reference:
// what is fixed at start-up (configuration, devices, storage, settings, hooks), the
// schedule, and this epoch's data (bundle, image, scan, result, station check, the stored
// epoch). Every buffer is reserved in reserve() (EpochCycle::start()) from [capacities]:
// the per-epoch path does not grow the heap.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "core/common/deadline.hpp"
#include "core/common/path_buffer.hpp"
#include "core/common/progress_meter.hpp"
#include "firmware/config/config.hpp"
#include "core/io/epoch_meta_reader.hpp"
#include "core/io/point_cloud.hpp"
#include "core/pipeline/epoch_processor.hpp"
#include "firmware/console/appliance_control.hpp"
#include "firmware/cycle/cycle_config.hpp"
#include "firmware/cycle/cycle_devices.hpp"
#include "firmware/cycle/cycle_state.hpp"
#include "firmware/cycle/image_download.hpp"
#include "firmware/cycle/progress.hpp"
#include "firmware/cycle/stored_epoch.hpp"
#include "firmware/storage/event_level.hpp"
#include "firmware/storage/raw_ring.hpp"
#include "firmware/storage/storage.hpp"

namespace firmware::cycle {

// What a step returns: the console's error codes (Timeout makes the next wake power-cycle
// the instrument) with the reason.
using StepStatus = core::Status<console::ControlError>;

struct StepContext {
  StepContext(const firmware::config::Config& config, CycleDevices devices, storage::Storage& db, storage::RawRing& ring,
              const std::filesystem::path& data_dir, CycleSettings settings);

  // Reserves this epoch's buffers from [capacities] (checked by the caller).
  void reserve();
  // An event in storage's events table (source "cycle"), on stderr when that fails.
  void event(storage::EventLevel level, std::string_view message);
  // The appliance's time: the time base plus the schedule clock, in UTC seconds; as ISO 8601.
  std::int64_t now_s() const;
  void iso_now(std::string& out) const;
  // A deadline `limit` after the running step started, on the step clock (none for 0).
  // When `watch`, reading its clock on the cycle's thread also reports progress, and a
  // cancelled epoch makes it expire at once (the pipeline then stops between its stages
  // or in its loops; the step sees cancelled()).
  core::Deadline step_deadline(std::chrono::milliseconds limit, bool watch = false);
  // The loaded bundle as the pipeline's input.
  core::pipeline::EpochInput input() const;
  // The running step's progress to the owner's sink, at most once per settings.progress; the
  // first a full interval after the step started. fraction NaN: that of the transfer that
  // runs (image_meter, scan_meter; else not known).
  void progress(double fraction = NAN);
  // The running epoch was asked to stop (EpochCycle::cancel()); steps that wait or compute
  // long check it and fail with kCancelled.
  bool cancelled() const { return cancel.load(std::memory_order_relaxed); }
  static constexpr const char* kCancelled = "cancelled";

  // Fixed at start-up (config_changed() updates the schedule, station and alarm settings).
  firmware::config::Config config;
  CycleDevices dev;
  storage::Storage& db;
  storage::RawRing& ring;
  std::filesystem::path data_dir;
  CycleSettings settings;
  std::function<void()> between_steps;       // the owner's hook (ConsoleServer::poll_once)
  std::function<void(const char*)> trace;    // step names and marks (EpochCycle::set_trace)
  std::function<void(const Progress&)> progress_sink;  // EpochCycle::set_progress
  std::atomic<bool> cancel{false};           // set from a signal handler or the console
  std::thread::id cycle_thread;              // the thread that runs the steps (start())
  // How far the running step's transfers got: the instrument's image download (blocks, its
  // watch_downloads()) and the scan file's read (points, cloud.progress); advanced on the
  // cycle's thread, whose every advance offers progress() a line (reserve()).
  core::ProgressMeter image_meter, scan_meter;

  // The schedule and the appliance's state.
  CycleState state = CycleState::Sleeping;
  std::int64_t epochs_run = 0;
  std::int64_t time_base_s = 0;
  hal::clock::TimePoint next_due{};
  hal::clock::TimePoint step_start{};  // of the running step, on the step clock
  hal::clock::TimePoint last_progress{};  // of the running step's last progress line
  bool power_cycle_next = false;       // the instrument stopped answering: cycle its power
  std::int64_t reference_id = 0;
  std::string last_epoch_time;         // of the newest stored epoch (a clock that went back shows)

  // This epoch.
  std::unique_ptr<core::pipeline::EpochProcessor> processor;
  core::io::EpochMeta meta;  // its paths stay empty: the files are meta_reader's
  core::io::EpochMetaReader meta_reader;
  cv::Mat grey;
  core::io::PointCloud cloud;
  core::PathBuffer bundle;   // the bundle taken this epoch (in the import store)
  ImageDownload download;    // the image fetched from the instrument (GeoCOM FTR), if it keeps it
  core::pipeline::EpochResult result;
  bool processed = false;
  std::array<std::optional<double>, hal::lvdt::kMaxChannels> lvdt_mm{};  // per channel of dev.lvdt (LvdtStep)
  console::StationCheckReport station;  // the last station check
  std::optional<std::int64_t> station_time_s;  // when it was measured (now_s(); none since start-up)
  std::int64_t alarm_epoch = 0;         // the latest epoch that raised the alarm (its output stays on)
  hal::clock::TimePoint started{};      // when the cycle was made, on the step clock (status: uptime)
  double station_residual_mm = 0;
  StoredEpoch last;

 private:
  storage::EventRecord event_;  // its strings reserved: an event costs no allocation
};

}  // namespace firmware::cycle
