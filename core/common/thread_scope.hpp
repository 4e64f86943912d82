#pragma once
// ThreadScope<Tag> marks, on the current thread, that execution is inside one kind of
// foreign code (the Tag names the kind). Allocation counters (tests/bench/alloc_counter,
// the cycle's allocation test) read active() to attribute each heap allocation: the
// project's own code must not allocate in the per-epoch path; what OpenCV's algorithms,
// C libraries (SQLite, mbedTLS) and the simulated devices allocate is reported as figures.
// The kinds: core::OpenCvScope (core/common/opencv_scope.hpp), core::LibraryScope (below),
// hal::sim::SimulationScope (hal/sim/simulation_scope.hpp).
//
// Put one on the stack right around the foreign call; scopes nest. It costs a thread-local
// increment and decrement.

namespace core {

template <class Tag>
class ThreadScope {
 public:
  ThreadScope() noexcept { ++depth(); }
  ~ThreadScope() { --depth(); }
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;

  // True while this thread is inside at least one scope of this kind.
  static bool active() noexcept { return depth() > 0; }

 private:
  static int& depth() noexcept {
    static thread_local int d = 0;
    return d;
  }
};

// A call into a C library other than OpenCV whose internal allocations are its own:
// SQLite (statements, page cache), mbedTLS (records, handshakes).
using LibraryScope = ThreadScope<struct LibraryTag>;

}  // namespace core
