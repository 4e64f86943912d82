#include "firmware/config/board_mapping.hpp"

namespace firmware::config {

board::common::BoardSettings board_settings(const Config& c) {
  board::common::BoardSettings b;
  b.instrument = c.instrument;
  b.lvdt = c.lvdt;
  b.gpio = c.gpio;
  b.watchdog = c.watchdog;
  b.rtc = c.rtc;
  b.lvdt_timeout_ms = c.cycle.lvdt_ms;
  b.image_width = c.capacities.image_width;
  b.image_height = c.capacities.image_height;
  b.scan_points = c.capacities.scan_points;
  for (const auto& p : c.control_points) b.control_points.push_back({p.x, p.y, p.h});
  return b;
}

}  // namespace firmware::config
