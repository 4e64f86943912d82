#include "hal/watchdog/kicking_clock.hpp"

#include <algorithm>

namespace hal::watchdog {

void KickingClock::sleep_for(clock::Duration d) {
  if (!watchdog_ || slice_.count() <= 0) return inner_.sleep_for(d);
  while (d.count() > 0) {
    const auto step = std::min(d, slice_);
    inner_.sleep_for(step);
    d -= step;
    if (!watchdog_->kick()) ++failed_kicks_;
  }
}

}  // namespace hal::watchdog
