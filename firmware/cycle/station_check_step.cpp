#include "firmware/cycle/station_check_step.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/strings.hpp"
#include "core/geometry/station_check.hpp"
#include "firmware/cycle/instrument_errors.hpp"

namespace firmware::cycle {

using console::ControlError;
using core::fail;
using hal::instrument::InstrumentError;

StepStatus StationCheckStep::measure(StepContext& c) {
  auto& check = c.station;
  check.points.clear();  // reserved in start()
  check.tolerance_mm = c.config.station_tolerance_mm;
  check.ok = true;
  auto& ins = *c.dev.instrument;
  auto st = ins.station();
  if (!st) return fail(from_instrument(st.code()), st.message());
  const auto limit = c.settings.station_check;
  const auto deadline = c.dev.step_clock->now() + limit;
  const core::geometry::Vec3 axis(st->e, st->n, st->h + st->instrument_height);
  if (auto t = ins.set_prism_target(true); !t && t.code() != InstrumentError::NotSupported)
    return fail(from_instrument(t.code()), "station check: " + t.message());
  for (const auto& cp : c.config.control_points) {
    if (c.dev.step_clock->now() > deadline)
      return fail(ControlError::Timeout, "station check took longer than " + std::to_string(limit.count()) + " ms");
    const core::geometry::Vec3 known(cp.x, cp.y, cp.h);
    const auto aim = core::geometry::aim_at(axis, known);
    if (auto p = ins.position({aim.hz, aim.v}); !p) return fail(from_instrument(p.code()), cp.name + ": " + p.message());
    auto adjust = ins.fine_adjust();  // onto the prism (ATR); NoTarget: none near the aim
    if (!adjust && adjust.code() != InstrumentError::NotSupported && adjust.code() != InstrumentError::NoTarget)
      return fail(from_instrument(adjust.code()), cp.name + ": " + adjust.message());
    auto m = adjust || adjust.code() == InstrumentError::NotSupported
                 ? ins.measure()
                 : core::Result<hal::instrument::PolarMeasurement, InstrumentError>(adjust.error());
    console::ControlPointCheck p;
    p.name = cp.name;
    if (!m) {
      if (m.code() != InstrumentError::NoTarget) return fail(from_instrument(m.code()), cp.name + ": " + m.message());
      p.deviation_mm = INFINITY;  // no target where it should be
    } else {
      p.deviation_mm = core::geometry::deviation_mm(axis, {m->hz, m->v, m->slope_distance}, known);
    }
    p.ok = p.deviation_mm <= check.tolerance_mm;
    check.ok = check.ok && p.ok;
    check.points.push_back(std::move(p));
  }
  c.station_time_s = c.now_s();
  return {};
}

StepStatus StationCheckStep::run(StepContext& c) {
  c.station_residual_mm = 0;
  if (!c.dev.instrument->capabilities().motorized) return {};  // import only: nothing to aim at
  if (auto st = measure(c); !st) return st;
  const auto& check = c.station;
  for (const auto& p : check.points) c.station_residual_mm = std::max(c.station_residual_mm, p.deviation_mm);
  if (check.ok) return {};
  std::string why = core::strprintf("station moved beyond %.1f mm:", check.tolerance_mm);
  for (const auto& p : check.points)
    if (!p.ok)
      why += " " + p.name + (std::isfinite(p.deviation_mm) ? core::strprintf(" %.1f mm", p.deviation_mm) : " not found");
  c.last.set_status(storage::EpochStatus::Flagged);
  return fail(ControlError::Failed, why + "; epoch not processed");
}

}  // namespace firmware::cycle
