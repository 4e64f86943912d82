#pragma once
// DeadlineWatch: one loop split over worker threads under a core::Deadline. Each thread
// asks stop(k) at its k-th item (the clock is read every kStride items, so the check costs
// nothing measurable per item), the first to see the deadline passed stops the others at
// their next look, and each adds the items it finished, so the error can say how far the
// loop got ("after 1536 of 4210 features"). Lives on the caller's stack: no allocation.
#include <atomic>
#include <cstddef>

#include "core/common/deadline.hpp"

namespace core {

class DeadlineWatch {
 public:
  static constexpr size_t kStride = 64;
  explicit DeadlineWatch(const Deadline& d) : d_(d) {}

  // True when the loop must stop before its k-th item (k counted from the chunk's start).
  bool stop(size_t k) {
    if (k % kStride != 0 || !d_.limited()) return false;
    if (stopped_.load(std::memory_order_relaxed)) return true;
    if (!d_.expired()) return false;
    stopped_.store(true, std::memory_order_relaxed);
    return true;
  }
  void finished(size_t items) { done_.fetch_add(items, std::memory_order_relaxed); }
  bool stopped() const { return stopped_.load(std::memory_order_relaxed); }
  size_t done() const { return done_.load(std::memory_order_relaxed); }

 private:
  const Deadline& d_;
  std::atomic<bool> stopped_{false};
  std::atomic<size_t> done_{0};
};

}  // namespace core
