#include "firmware/cycle/wake_step.hpp"

namespace firmware::cycle {

using storage::EventLevel;

StepStatus WakeStep::run(StepContext& c) {
  auto& dev = c.dev;
  if (dev.on_wake) dev.on_wake(c.epochs_run);
  if (dev.status_led)
    if (auto st = dev.status_led->set(true); !st) c.event(EventLevel::Warn, "status_led: " + st.message());
  if (dev.wake_in) {  // high = the technician's button (or a wake source) is active
    auto level = dev.wake_in->get();
    if (!level) c.event(EventLevel::Warn, "wake_in: " + level.message());
    else if (*level) c.event(EventLevel::Info, "wake: the wake input is active");
  }
  // ISO 8601 UTC times compare as text. The cycle's clock is monotonic; the time base comes
  // from the wall clock at start-up, which may have been set back (RTC lost, NTP step).
  const auto& time = c.last.record.time;
  if (!c.last_epoch_time.empty() && time < c.last_epoch_time)
    c.event(EventLevel::Warn, "clock: epoch time " + time + " is before the previous epoch's " + c.last_epoch_time +
                                  " (the clock went back)");
  return {};
}

}  // namespace firmware::cycle
