#pragma once
// The appliance's configuration: what docs/config.md documents, as validated values.
// Filled by load_config() (core/config/config_loader.hpp) from the board file and the site
// file; every field has a range in the schema (core/config/config_schema.hpp).
#include <cstdint>
#include <string>
#include <vector>

namespace core::config {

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

struct InstrumentConfig {
  std::string protocol;  // geocom | bundle | sim
  std::string path;      // serial device, or the directory watched for bundles
  std::int64_t baud = 0;
  std::string import_dir{};  // geocom: where the instrument's exports (image + scan) arrive
  std::string image = "ftr";  // geocom/sim: ftr = downloaded from the instrument, export = in the export
  double temperature_c = 12;      // air at the instrument, for TMC_SetAtmCorr (12 C, 1013.25 hPa: 0 ppm)
  double pressure_hpa = 1013.25;
};

// One LVDT channel: [lvdt] channel = ID key=value ... (the [lvdt] keys of the same names
// are each channel's defaults); without channel lines, one channel LVDT1 of those keys.
struct LvdtChannelConfig {
  std::string id;                  // the sensor's id in the epoch bundles and records
  std::int64_t address = 0;        // Modbus slave address
  std::int64_t function = 0;       // Modbus function 3 (holding) or 4 (input registers)
  std::int64_t reg = 0;            // the first register of the value
  std::string type = "float32";    // int16 | uint16 | int32 | float32
  std::string word_order = "msw_first";  // msw_first | lsw_first (int32, float32)
  double scale = 1.0;              // mm per unit of the conditioner's value
  double offset = 0;               // mm added after scaling
  std::string status_register = "yes";  // yes (flags in the register after the value) | no
};
inline constexpr size_t kMaxLvdtChannels = 8;

struct LvdtConfig {
  std::string protocol;  // modbus | ascii | sim
  std::string path;
  std::int64_t baud = 0;
  std::string framing = "8E1";  // 8N1 | 8E1 | 8O1 | 8N2 (docs/config.md: why 8E1)
  std::int64_t address = 0;        // the channels' defaults, as LvdtChannelConfig
  std::int64_t function = 0;
  std::int64_t reg = 0;
  std::string type = "float32";
  std::string word_order = "msw_first";
  double scale = 1.0;
  double offset = 0;
  std::string status_register = "yes";
  std::int64_t warmup_ms = 0;  // after switching [gpio] sensor_power on, before reading
  std::vector<LvdtChannelConfig> channels;  // 1 .. kMaxLvdtChannels after loading

  // A channel of the keys above: LVDT1, the only one when no channel lines are given.
  LvdtChannelConfig key_channel(std::string id = "LVDT1") const {
    return {std::move(id), address, function, reg, type, word_order, scale, offset, status_register};
  }
};

struct GpioConfig {
  std::string chip;
  std::string instrument_power, sensor_power, status_led, alarm_out, wake_in;  // line names
};

struct WatchdogConfig {  // [watchdog] the hardware watchdog
  std::string path;          // /dev/watchdog, or "none"
  std::int64_t timeout_s = 0;
};

struct RtcConfig {  // [rtc]
  std::string wakealarm;  // sysfs wake alarm (/sys/class/rtc/rtc0/wakealarm), or "none"
};

struct UplinkConfig {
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
  InstrumentConfig instrument;
  LvdtConfig lvdt;
  GpioConfig gpio;
  WatchdogConfig watchdog;
  RtcConfig rtc;
  UplinkConfig uplink;
  ConsoleConfig console;
  CycleTimeouts cycle;
};

}  // namespace core::config
