#pragma once
// The cycle's own settings: step timeouts, retries, the alarm's minimum support. The
// timeouts come from the configuration's [cycle] section (docs/config.md) through
// cycle_settings(); the defaults here are those of the schema.
#include <chrono>

#include "firmware/config/config.hpp"
#include "firmware/cycle/cycle_state.hpp"

namespace firmware::cycle {

struct CycleSettings {
  std::chrono::milliseconds wake{5000};           // the wake step (checked after it)
  std::chrono::milliseconds power_settle{200};    // after switching the instrument on
  std::chrono::milliseconds instrument{10000};    // ping retries until it answers
  int ping_attempts = 5;
  std::chrono::milliseconds station_check{30000};
  std::chrono::milliseconds image{30000};         // take_image (checked after it returns)
  std::chrono::milliseconds acquire{120000};      // then until the scan's bundle is taken
  std::chrono::milliseconds import_poll{20};
  std::chrono::milliseconds lvdt{500};            // one reading (the LVDT driver's timeout)
  std::chrono::milliseconds process{300000};      // cut short (core::Deadline in the pipeline)
  std::chrono::milliseconds persist{30000};       // cut short: SQLite interrupted, raw copy stopped
  std::chrono::milliseconds uplink{10000};        // MQTT connect and acknowledgements
  // An alarm needs at least this many significant points beyond dh_limit_mm (and this
  // fraction of the accepted points): one mismatched feature must not raise it.
  int alarm_min_points = 3;
  double alarm_min_fraction = 0.005;
  // Progress lines of a running step at most this often (Progress, EpochCycle::set_progress).
  std::chrono::milliseconds progress{1000};
  bool reports = true;  // displacements.csv + vectors.png per epoch in <data>/reports/<id>/

  // The limit a step is checked against after it ran (0 = the step keeps its own deadline).
  std::chrono::milliseconds limit(CycleState s) const {
    return s == CycleState::Wake ? wake : std::chrono::milliseconds(0);
  }
};

// The settings with the timeouts of the configuration's [cycle] section.
CycleSettings cycle_settings(const firmware::config::Config& config);

}  // namespace firmware::cycle
