#pragma once
// Deadline: a cooperative time limit for a long computation (the epoch's processing, the
// storing of an epoch). A value type holding a time point on a monotonic clock:
// std::chrono::steady_clock (after()), or any other clock given as a function and its
// context (at(): the appliance's step clock, which tests can move). The default one never
// expires. The computation calls expired() between its stages and every 64 items of its
// long loops and stops with an error naming the stage and how far it got; a deadline that
// does not expire changes nothing in the results. expired() only reads the clock: no
// allocation, no lock, safe from any thread that may read the clock.
// Loops split over worker threads check it through DeadlineWatch (deadline_watch.hpp).
#include <chrono>

namespace core {

class Deadline {
 public:
  using Ticks = std::chrono::nanoseconds;  // since the clock's epoch
  using NowFn = Ticks (*)(const void* clock);

  Deadline() = default;  // never expires
  // `limit` after now on std::chrono::steady_clock.
  static Deadline after(std::chrono::milliseconds limit) {
    return Deadline(steady_now(nullptr) + limit, limit, &steady_now, nullptr);
  }
  // At `until` on the clock that now(clock) reads; `limit` is for the messages.
  static Deadline at(Ticks until, std::chrono::milliseconds limit, NowFn now, const void* clock) {
    return Deadline(until, limit, now, clock);
  }

  bool expired() const { return now_ && now_(clock_) >= until_; }
  bool limited() const { return now_ != nullptr; }
  // The limit it was made with (for messages: "time limit 300000 ms reached in ...").
  long long limit_ms() const { return limit_.count(); }

 private:
  Deadline(Ticks until, std::chrono::milliseconds limit, NowFn now, const void* clock)
      : until_(until), limit_(limit), now_(now), clock_(clock) {}
  static Ticks steady_now(const void*) { return std::chrono::steady_clock::now().time_since_epoch(); }

  Ticks until_{0};
  std::chrono::milliseconds limit_{0};
  NowFn now_ = nullptr;
  const void* clock_ = nullptr;
};

}  // namespace core
