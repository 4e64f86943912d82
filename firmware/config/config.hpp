#pragma once
// The appliance's configuration: what docs/config.md documents, as validated values.
// Filled by load_config() (firmware/config/config_loader.hpp) from the board file and the
// site file; every field has a range in the schema (firmware/config/config_schema.hpp). The
// device sections are the board's plain types (board/common/board_settings.hpp);
// board_settings() (board_mapping.hpp) hands them to a board.
#include <cstdint>
#include <string>
#include <vector>

#include "board/common/board_settings.hpp"
#include "hal/lvdt/displacement_sensor.hpp"

namespace firmware::config {

struct ControlPoint {  // [station] point = NAME X Y H (world, metres)
  std::string name;
  double x = 0, y = 0, h = 0;
};

struct Capacities {  // reserved once at start-up; exceeding one is an error
  std::int64_t image_width = 0, image_height = 0;
  std::int64_t scan_points = 0;
  std::int64_t features = 0;
  std::int64_t queue_depth = 0;  // epochs waiting for the uplink
};

struct UplinkSection {  // the [uplink] keys (firmware::uplink::UplinkConfig is what the uplink runs with)
  std::string host;  // empty = no uplink
  std::int64_t port = 0;
  std::string ca, cert, key;
  std::string window;  // "HH:MM-HH:MM", daily transmit window (UTC)
  int window_start_min = 0, window_end_min = 0;  // parsed from window
};

struct ConsoleConfig {
  std::string pin_file;
  std::int64_t pin_attempts = 0;   // wrong PINs before the lockout
  std::int64_t pin_lockout_s = 0;
  std::string socket;      // UNIX socket a running appliance serves the console on
  std::int64_t line_max = 0;       // longest accepted input line
};

struct CycleTimeouts {  // [cycle] the time limit of each step of the epoch cycle, ms
  std::int64_t wake_ms = 0;           // the board's wake step
  std::int64_t power_up_ms = 0;       // settle time after switching the instrument on
  std::int64_t instrument_ms = 0;     // until the instrument answers (pings, retries)
  std::int64_t station_check_ms = 0;  // all control points
  std::int64_t image_ms = 0;          // the instrument takes the image
  std::int64_t scan_ms = 0;           // then until the complete epoch (scan) is imported
  std::int64_t lvdt_ms = 0;           // one LVDT reading (the driver's reply timeout)
  std::int64_t processing_ms = 0;     // processing against the reference
  std::int64_t persist_ms = 0;        // storage of the epoch, results and raw files
  std::int64_t uplink_ms = 0;         // MQTT connect / acknowledgement
};

struct Config {
  std::string appliance_id;
  std::string data_dir;
  std::int64_t schedule_interval_s = 0;
  std::int64_t reference_epoch = 0;  // 0 = none yet
  std::int64_t raw_quota_mb = 0;
  double station_tolerance_mm = 0;
  std::vector<ControlPoint> control_points;
  double alarm_dh_limit_mm = 0;
  double alarm_significance = 0;
  Capacities capacities;
  board::common::InstrumentSettings instrument;
  hal::lvdt::LvdtSettings lvdt;
  board::common::GpioSettings gpio;
  board::common::WatchdogSettings watchdog;
  board::common::RtcSettings rtc;
  UplinkSection uplink;
  ConsoleConfig console;
  CycleTimeouts cycle;
};

}  // namespace firmware::config
