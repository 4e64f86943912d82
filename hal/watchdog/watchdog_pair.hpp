#pragma once
// WatchdogPair: two watchdogs kicked as one (the board's hardware watchdog and systemd's
// service watchdog, hal::systemd::SdNotifier). Either may be absent (nullptr). Every call
// goes to both; the first error is returned. timeout() is the shorter of the two that are
// set (0 = none), so a KickingClock sliced by it feeds both in time.
#include "hal/watchdog/watchdog.hpp"

namespace hal::watchdog {

class WatchdogPair final : public Watchdog {
 public:
  WatchdogPair() = default;
  WatchdogPair(Watchdog* first, Watchdog* second) : a_(first), b_(second) {}
  void set(Watchdog* first, Watchdog* second) { a_ = first, b_ = second; }
  bool empty() const { return !a_ && !b_; }

  core::Status<DeviceError> start(std::chrono::seconds timeout) override;
  core::Status<DeviceError> kick() override;
  core::Status<DeviceError> stop() override;
  std::chrono::seconds timeout() const override;

 private:
  template <class F>
  core::Status<DeviceError> both(F f);
  Watchdog* a_ = nullptr;
  Watchdog* b_ = nullptr;
};

}  // namespace hal::watchdog
