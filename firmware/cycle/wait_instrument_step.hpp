#pragma once
// WaitInstrumentStep: pings the instrument until it answers (ping_attempts within the
// instrument limit), then sets the configured atmosphere (temperature, pressure) where the
// instrument corrects its distances for it.
#include "firmware/cycle/step_context.hpp"

namespace firmware::cycle {

class WaitInstrumentStep {
 public:
  StepStatus run(StepContext& c);

 private:
  StepStatus set_atmosphere(StepContext& c);
};

}  // namespace firmware::cycle
