#pragma once
// The sim board's configuration shared by the epoch-cycle tests (tests/firmware/cycle,
// tests/firmware/faults): hourly epochs, 648x486 images, three control points, the
// simulated instrument, Modbus LVDT and GPIO chip.
#include <string>

#include "firmware/config/config.hpp"

namespace rgbdmon_test {

inline firmware::config::Config small_sim_config(const std::string& appliance_id) {
  firmware::config::Config c;
  c.appliance_id = appliance_id;
  c.schedule_interval_s = 3600;
  c.raw_quota_mb = 64;
  c.station_tolerance_mm = 3.0;
  c.control_points = {{"CP1", 10.0, 25.0, 1.5}, {"CP2", -8.0, 24.0, 1.2}, {"CP3", 0.5, 30.0, 3.0}};
  c.alarm_dh_limit_mm = 5.0;
  c.alarm_significance = 0.05;
  c.capacities = {648, 486, 60000, 5000, 16};
  c.instrument = {"sim", "auto", 115200, ""};
  c.lvdt.protocol = "sim";
  c.lvdt.baud = 9600;
  c.lvdt.address = 1;
  c.lvdt.function = 3;
  c.lvdt.word_order = "msw_first";
  c.gpio = {"sim", "INSTR_PWR", "SENSOR_PWR", "STATUS_LED", "ALARM_OUT", "WAKE_IN"};
  return c;
}

}  // namespace rgbdmon_test
