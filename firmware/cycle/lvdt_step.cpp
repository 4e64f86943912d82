#include "firmware/cycle/lvdt_step.hpp"

namespace firmware::cycle {

using console::ControlError;
using core::fail;
using hal::lvdt::SensorError;

core::Result<hal::lvdt::Displacement, SensorError> LvdtStep::read_powered(StepContext& c) {
  const auto& d = c.dev;
  if (d.sensor_power) {
    if (auto st = d.sensor_power->set(true); !st) return fail(SensorError::Io, "sensor_power: " + st.message());
    d.step_clock->sleep_for(std::chrono::milliseconds(c.config.lvdt.warmup_ms));
  }
  auto r = d.lvdt->read();
  if (d.sensor_power) (void)d.sensor_power->set(false);  // a failure shows at power down
  return r;
}

StepStatus LvdtStep::run(StepContext& c) {
  mm_.reset();
  if (!c.dev.lvdt) return {};
  auto r = read_powered(c);
  if (r) {
    mm_ = r->mm;
    state_ = "ok";
  } else {
    state_ = r.code() == SensorError::NoProbe ? "no probe" : r.code() == SensorError::OverRange ? "out of range" : "error";
    c.event(storage::EventLevel::Warn, "lvdt: " + c.dev.lvdt_id + " " + state_ + ": " + r.message());
  }
  // The appliance's own reading replaces the bundle's: never a number without a valid state.
  for (auto& s : c.meta.sensors)
    if (s.id == c.dev.lvdt_id) s.reading_mm = mm_;
  c.last.record.lvdt_mm = mm_;
  return {};
}

core::Result<std::vector<console::LvdtValue>, ControlError> LvdtStep::read_for_console(StepContext& c) {
  if (!c.dev.lvdt) return fail(ControlError::Unavailable, "no LVDT configured");
  std::vector<console::LvdtValue> out(1);
  out[0].id = c.dev.lvdt_id;
  auto r = read_powered(c);
  if (r) {
    out[0].mm = r->mm;
    out[0].state = "ok";
  } else if (r.code() == SensorError::NoProbe || r.code() == SensorError::OverRange) {
    out[0].state = r.code() == SensorError::NoProbe ? "no probe" : "out of range";
  } else {
    return fail(r.code() == SensorError::Timeout ? ControlError::Timeout : ControlError::Device, r.message());
  }
  return out;
}

}  // namespace firmware::cycle
