#include "hal/watchdog/watchdog_pair.hpp"

namespace hal::watchdog {

template <class F>
core::Status<DeviceError> WatchdogPair::both(F f) {
  core::Status<DeviceError> first;
  for (Watchdog* w : {a_, b_})
    if (w)
      if (auto st = f(*w); !st && first) first = std::move(st);
  return first;
}

core::Status<DeviceError> WatchdogPair::start(std::chrono::seconds timeout) {
  return both([timeout](Watchdog& w) { return w.start(timeout); });
}
core::Status<DeviceError> WatchdogPair::kick() {
  return both([](Watchdog& w) { return w.kick(); });
}
core::Status<DeviceError> WatchdogPair::stop() {
  return both([](Watchdog& w) { return w.stop(); });
}

std::chrono::seconds WatchdogPair::timeout() const {
  std::chrono::seconds t{0};
  for (const Watchdog* w : {a_, b_})
    if (w && w->timeout().count() > 0 && (t.count() == 0 || w->timeout() < t)) t = w->timeout();
  return t;
}

}  // namespace hal::watchdog
