#pragma once
// ProgressMeter: how far a long piece of work got, `done` of `total` units (image blocks
// downloaded, bytes of a scan file read, features refined), for the people watching (the
// console's progress lines). The working side advances it, the watching side reads
// fraction(); both are relaxed atomics: no lock, no allocation, any thread may advance it
// (the pipeline's worker threads do) and any thread may read it.
// An optional observer is called after every advance() on the advancing thread: set one
// only where that thread is the watcher's own (the cycle's thread during an image
// download); worker threads' meters are read from the watcher's clock reads instead. The
// observer's false asks the work to stop (a cancelled epoch): advance() returns it, and
// work that can stop between its units (the image download) stops there.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>

namespace core {

class ProgressMeter {
 public:
  using Observer = bool (*)(void* context);  // false: stop, please

  // A new piece of work of `total` units (0 = not known: fraction() is NaN).
  void begin(std::uint64_t total) {
    done_.store(0, std::memory_order_relaxed);
    total_.store(total, std::memory_order_relaxed);
  }
  // `done` units so far (never more than the total in fraction()); false when the
  // observer asks the work to stop.
  bool advance_to(std::uint64_t done) {
    done_.store(done, std::memory_order_relaxed);
    return !observer_ || observer_(context_);
  }
  bool advance(std::uint64_t units = 1) {
    done_.fetch_add(units, std::memory_order_relaxed);
    return !observer_ || observer_(context_);
  }
  // The work is over (or failed): nothing known any more.
  void end() { total_.store(0, std::memory_order_relaxed); }

  // 0..1, NaN when no work with a known total is going on.
  double fraction() const {
    const std::uint64_t t = total_.load(std::memory_order_relaxed);
    if (t == 0) return NAN;
    return std::min(1.0, double(done_.load(std::memory_order_relaxed)) / double(t));
  }
  std::uint64_t done() const { return done_.load(std::memory_order_relaxed); }
  std::uint64_t total() const { return total_.load(std::memory_order_relaxed); }

  void set_observer(Observer f, void* context) {
    observer_ = f;
    context_ = context;
  }

 private:
  std::atomic<std::uint64_t> done_{0}, total_{0};
  Observer observer_ = nullptr;
  void* context_ = nullptr;
};

}  // namespace core
