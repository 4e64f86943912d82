#include "firmware/cycle/wait_instrument_step.hpp"

#include "firmware/cycle/instrument_errors.hpp"

namespace firmware::cycle {

using console::ControlError;
using core::fail;

StepStatus WaitInstrumentStep::run(StepContext& c) {
  const auto& t = c.settings;
  const auto deadline = c.dev.step_clock->now() + t.instrument;
  std::string last;
  for (int i = 0; i < t.ping_attempts && c.dev.step_clock->now() < deadline; ++i) {
    auto r = c.dev.instrument->ping();
    if (r) return set_atmosphere(c);
    last = r.message();
  }
  return fail(ControlError::Timeout, "instrument does not answer after " + std::to_string(t.ping_attempts) +
                                         " pings: " + last);
}

StepStatus WaitInstrumentStep::set_atmosphere(StepContext& c) {
  const auto& a = c.config.instrument;
  auto st = c.dev.instrument->set_atmosphere(a.temperature_c, a.pressure_hpa);
  if (!st && st.code() != hal::instrument::InstrumentError::NotSupported)
    return fail(from_instrument(st.code()), "atmospheric correction: " + st.message());
  return {};
}

}  // namespace firmware::cycle
