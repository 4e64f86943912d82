#pragma once
// What a board reads of the configuration: the device sections ([instrument], [lvdt],
// [gpio], [watchdog], [rtc]) as plain values, plus the few other values the wiring needs.
// The schema, the loader and the appliance's Config that holds these sections are
// firmware/config; firmware::config::board_settings() fills a BoardSettings from a Config.
// Header-only and standard-library types only (hal/lvdt/lvdt_settings.hpp likewise), so
// the configuration includes it without linking the board.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/lvdt/lvdt_settings.hpp"

namespace board::common {

struct InstrumentSettings {  // [instrument]
  std::string protocol;  // geocom | bundle | sim
  std::string path;      // serial device, or the directory watched for bundles
  std::int64_t baud = 0;
  std::string import_dir{};  // geocom: where the instrument's exports (image + scan) arrive
  std::string image = "ftr";  // geocom/sim: ftr = downloaded from the instrument, export = in the export
  double temperature_c = 12;      // air at the instrument, for TMC_SetAtmCorr (12 C, 1013.25 hPa: 0 ppm)
  double pressure_hpa = 1013.25;
};

struct GpioSettings {  // [gpio]
  std::string chip;
  std::string instrument_power, sensor_power, status_led, alarm_out, wake_in;  // line names
};

struct WatchdogSettings {  // [watchdog] the hardware watchdog
  std::string path;          // /dev/watchdog, or "none"
  std::int64_t timeout_s = 0;
};

struct RtcSettings {  // [rtc]
  std::string wakealarm;  // sysfs wake alarm (/sys/class/rtc/rtc0/wakealarm), or "none"
};

struct BoardSettings {
  InstrumentSettings instrument;
  hal::lvdt::LvdtSettings lvdt;
  GpioSettings gpio;
  WatchdogSettings watchdog;
  RtcSettings rtc;
  std::int64_t lvdt_timeout_ms = 0;  // [cycle] lvdt_ms: one LVDT reading (the driver's reply timeout)
  // The simulated board's scene: the camera's image size and the scan's points
  // ([capacities]), and where its prisms stand ([station] point: world E N H, metres).
  std::int64_t image_width = 0, image_height = 0, scan_points = 0;
  std::vector<std::array<double, 3>> control_points;
};

}  // namespace board::common
