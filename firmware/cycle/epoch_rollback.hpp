#pragma once
// EpochRollback: what the cycle does when persisting an epoch failed.
// fail_stored(): the epoch is stored but a later part failed (raw quota, disk full): the
// stored row becomes failed with the reason. discard(): persist ran out of time: its
// transaction is rolled back, the raw files and reports removed, and the epoch stored
// again as a failed row of its own (no results), the event recorded (on stderr when even
// that fails).
#include <string>

#include "firmware/cycle/step_context.hpp"

namespace firmware::cycle {

class EpochRollback {
 public:
  void fail_stored(StepContext& c, const std::string& reason);
  void discard(StepContext& c, const std::string& reason);
};

}  // namespace firmware::cycle
