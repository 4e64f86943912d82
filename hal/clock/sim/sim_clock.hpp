#pragma once
// SimClock: a simulated monotonic clock for tests. now() moves only when sleep_for() or
// advance() is called, so time-dependent logic (backoff, retry delays) is deterministic
// and instant. Thread-safe.
#include <atomic>

#include "hal/clock/clock.hpp"

namespace hal::clock::sim {

class SimClock final : public Clock {
 public:
  TimePoint now() const override { return TimePoint(Duration(ns_.load())); }
  void sleep_for(Duration d) override { advance(d); }
  void advance(Duration d) { if (d.count() > 0) ns_ += d.count(); }

 private:
  std::atomic<long long> ns_{0};
};

}  // namespace hal::clock::sim
