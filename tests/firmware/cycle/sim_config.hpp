#pragma once
// The sim board's configuration shared by the epoch-cycle tests (tests/firmware/cycle,
// tests/firmware/faults, tests/arm): hourly epochs, 648x486 images, three control points,
// the simulated instrument, Modbus LVDT and GPIO chip; the quick board options and cycle
// settings of those tests; three LVDT channels on one Modbus line (also tests/firmware/board).
#include <chrono>
#include <string>

#include "board/sim/sim_board.hpp"
#include "firmware/config/config.hpp"
#include "firmware/cycle/cycle_config.hpp"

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

// A small scan and a driver that gives up at once (200 ms, no retries): a fault shows fast.
inline board::sim::SimBoardOptions quick_board_options(board::sim::SimBoardOptions opt = {}) {
  opt.scan_points = 40000;
  opt.reply_timeout = std::chrono::milliseconds(200);
  opt.retries = 0;
  return opt;
}

// Step timeouts of a sim epoch (2 s instrument, 3 pings, 20 s acquisition, 20 ms power
// settle, generous for qemu) and no report files.
inline firmware::cycle::CycleSettings quick_cycle_settings() {
  firmware::cycle::CycleSettings s;
  s.instrument = std::chrono::milliseconds(2000);
  s.ping_attempts = 3;
  s.acquire = std::chrono::milliseconds(20000);
  s.power_settle = std::chrono::milliseconds(20);
  s.reports = false;
  return s;
}

// WEST, MID, EAST on one line: WEST at slave 1 (the defaults), MID at slave 2 read with
// function 0x04 as int16 in um, EAST at slave 3 (its data type is the caller's).
inline void three_lvdt_channels(hal::lvdt::LvdtSettings& lvdt) {
  lvdt.channels = {lvdt.key_channel("WEST"), lvdt.key_channel("MID"), lvdt.key_channel("EAST")};
  lvdt.channels[1].address = 2;
  lvdt.channels[1].function = 4;
  lvdt.channels[1].type = "int16";
  lvdt.channels[1].scale = 0.001;
  lvdt.channels[2].address = 3;
}

}  // namespace rgbdmon_test
