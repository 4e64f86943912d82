#pragma once
// KickingClock: a Clock that keeps a watchdog fed while the appliance waits. It forwards to
// another clock; once a watchdog is attached, every sleep_for() is cut into slices of at
// most `slice` with a kick after each, so a long wait (the hour between epochs, an export
// that takes minutes) never lets the watchdog expire, while a hang outside a sleep still
// does. A failing kick is counted (failed_kicks()); the caller reports it.
#include <cstdint>

#include "hal/clock/clock.hpp"
#include "hal/watchdog/watchdog.hpp"

namespace hal::watchdog {

class KickingClock final : public clock::Clock {
 public:
  explicit KickingClock(clock::Clock& inner) : inner_(inner) {}
  // slice > 0; the watchdog must outlive the clock's use.
  void attach(Watchdog& watchdog, clock::Duration slice) { watchdog_ = &watchdog, slice_ = slice; }

  clock::TimePoint now() const override { return inner_.now(); }
  void sleep_for(clock::Duration d) override;
  std::int64_t failed_kicks() const { return failed_kicks_; }

 private:
  clock::Clock& inner_;
  Watchdog* watchdog_ = nullptr;
  clock::Duration slice_{0};
  std::int64_t failed_kicks_ = 0;
};

}  // namespace hal::watchdog
