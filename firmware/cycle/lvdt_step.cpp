#include "firmware/cycle/lvdt_step.hpp"

namespace firmware::cycle {

using console::ControlError;
using core::fail;
using hal::lvdt::SensorError;

namespace {

using console::LvdtState;

// The event's word for a channel's fault (a timeout is an "error" there, with its message).
LvdtState state_of(SensorError e) {
  return e == SensorError::NoProbe ? LvdtState::NoProbe : e == SensorError::OverRange ? LvdtState::OutOfRange : LvdtState::Error;
}

}  // namespace

template <class F>
void LvdtStep::read_powered(StepContext& c, F&& each) {
  const auto& d = c.dev;
  if (d.sensor_power) {
    if (auto st = d.sensor_power->set(true); !st) {
      for (size_t i = 0; i < d.lvdt_count; ++i) each(i, Reading(fail(SensorError::Io, "sensor_power: " + st.message())));
      return;
    }
    d.step_clock->sleep_for(std::chrono::milliseconds(c.config.lvdt.warmup_ms));
  }
  for (size_t i = 0; i < d.lvdt_count; ++i) each(i, d.lvdt[i].sensor->read());
  if (d.sensor_power) (void)d.sensor_power->set(false);  // a failure shows at power down
}

StepStatus LvdtStep::run(StepContext& c) {
  for (auto& v : c.lvdt_mm) v.reset();
  if (c.dev.lvdt_count == 0) return {};
  read_powered(c, [&](size_t i, const Reading& r) {
    if (r) {
      c.lvdt_mm[i] = r->mm;
      return;
    }
    // A channel's fault leaves its value empty with a named warning; the epoch stays ok.
    c.event(storage::EventLevel::Warn, "lvdt: " + c.dev.lvdt[i].id + " " + to_string(state_of(r.code())) + ": " + r.message());
  });
  // The appliance's own readings replace the bundle's: never a number without a valid state.
  for (size_t i = 0; i < c.dev.lvdt_count; ++i)
    for (auto& s : c.meta.sensors)
      if (s.id == c.dev.lvdt[i].id) s.reading_mm = c.lvdt_mm[i];
  c.last.record.lvdt_mm = c.lvdt_mm[0];  // the epochs table keeps the first channel; all go to the uplink
  return {};
}

core::Result<std::vector<console::LvdtValue>, ControlError> LvdtStep::read_for_console(StepContext& c) {
  if (c.dev.lvdt_count == 0) return fail(ControlError::Unavailable, "no LVDT configured");
  std::vector<console::LvdtValue> out(c.dev.lvdt_count);
  size_t failed = 0;
  std::optional<core::Error<ControlError>> first_error;
  read_powered(c, [&](size_t i, const Reading& r) {
    out[i].id = c.dev.lvdt[i].id;
    if (r) {
      out[i].mm = r->mm;
      out[i].state = LvdtState::Ok;
    } else if (r.code() == SensorError::NoProbe || r.code() == SensorError::OverRange) {
      out[i].state = state_of(r.code());
    } else {
      out[i].state = r.code() == SensorError::Timeout ? LvdtState::Timeout : LvdtState::Error;
      out[i].detail = r.message();
      ++failed;
      if (!first_error)
        first_error = fail(r.code() == SensorError::Timeout ? ControlError::Timeout : ControlError::Device, r.message());
    }
  });
  if (failed == out.size()) return *first_error;  // nothing answered: the line or the port
  return out;
}

}  // namespace firmware::cycle
