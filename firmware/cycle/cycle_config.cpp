#include "firmware/cycle/cycle_config.hpp"

namespace firmware::cycle {

CycleSettings cycle_settings(const firmware::config::Config& config) {
  using ms = std::chrono::milliseconds;
  const auto& c = config.cycle;
  CycleSettings s;
  s.wake = ms(c.wake_ms);
  s.power_settle = ms(c.power_up_ms);
  s.instrument = ms(c.instrument_ms);
  s.station_check = ms(c.station_check_ms);
  s.image = ms(c.image_ms);
  s.acquire = ms(c.scan_ms);
  s.lvdt = ms(c.lvdt_ms);
  s.process = ms(c.processing_ms);
  s.persist = ms(c.persist_ms);
  s.uplink = ms(c.uplink_ms);
  return s;
}

}  // namespace firmware::cycle
