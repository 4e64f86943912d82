#pragma once
// CycleControl: the console's side of the epoch cycle (firmware::console::ApplianceControl)
// on top of the cycle's steps. Device commands run only while the cycle sleeps (Busy
// otherwise) and power the instrument for themselves; `epoch run` runs one epoch now
// (without re-entering the console from between its steps); a reference set from the
// console is loaded and its geometry queued; a changed configuration applies its
// schedule, station and alarm settings (capacities and devices are fixed at start-up).
#include <cstdint>
#include <vector>

#include "firmware/console/appliance_control.hpp"
#include "firmware/cycle/lvdt_step.hpp"
#include "firmware/cycle/power_step.hpp"
#include "firmware/cycle/reference_step.hpp"
#include "firmware/cycle/station_check_step.hpp"
#include "firmware/cycle/step_context.hpp"

namespace firmware::cycle {

class EpochCycle;

class CycleControl final : public console::ApplianceControl {
 public:
  struct Steps {
    PowerStep& power;
    LvdtStep& lvdt;
    StationCheckStep& station;
    ReferenceStep& reference;
  };
  CycleControl(EpochCycle& cycle, StepContext& c, Steps steps) : cycle_(cycle), c_(c), steps_(steps) {}

  console::ApplianceStatus status() override;
  core::Result<console::EpochOutcome, console::ControlError> run_epoch() override;
  core::Result<std::vector<console::LvdtValue>, console::ControlError> read_lvdt() override;
  core::Result<console::InstrumentInfo, console::ControlError> ping_instrument() override;
  core::Result<console::StationCheckReport, console::ControlError> check_station() override;
  std::vector<console::SelfTestItem> self_test() override;
  void reference_changed(std::int64_t epoch_id) override;
  void config_changed(const firmware::config::Config& config) override;
  core::Result<std::string, console::ControlError> cancel_epoch() override;

 private:
  StepStatus idle() const;  // Busy while an epoch runs
  EpochCycle& cycle_;
  StepContext& c_;
  Steps steps_;
};

}  // namespace firmware::cycle
