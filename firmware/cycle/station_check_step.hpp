#pragma once
// StationCheckStep: the instrument measures the configured control points (aim, ATR fine
// adjust onto the prism, measure) and each is compared with its known coordinates
// (core/geometry/station_check.hpp). Beyond tolerance_mm the epoch is flagged and not
// processed. An instrument that cannot aim (import only) skips the check.
#include "firmware/cycle/step_context.hpp"

namespace firmware::cycle {

class StationCheckStep {
 public:
  StepStatus run(StepContext& c);
  // Measures the control points into c.station (also the console's `station check`).
  StepStatus measure(StepContext& c);
};

}  // namespace firmware::cycle
