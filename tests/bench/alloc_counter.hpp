#pragma once
// Counts heap allocations in this process (link alloc_counter.cpp into the executable: it
// replaces the global operator new/delete and the malloc family): C++ operator new (the
// project's code and C++ inside libraries) and C malloc-family calls not made by operator
// new (OpenCV's cv::fastMalloc for cv::Mat buffers, C libraries). Counting is on only while
// enabled; the live heap (bytes allocated and not yet freed) is tracked always.
// Each counted allocation is attributed by the thread scopes active where it happens
// (core/common/thread_scope.hpp), the first that applies:
//   Simulation  hal::sim::SimulationScope: the simulated devices of the sim board
//   OpenCv      core::OpenCvScope, and OpenCV's own worker threads: its internal temporaries
//   Library     core::LibraryScope: C libraries (SQLite, mbedTLS)
//   Own         everything else: the project's code (and the standard library it calls)
#include <cstddef>

namespace bench {

struct AllocCounts {
  size_t news = 0;     // operator new / new[]
  size_t mallocs = 0;  // malloc, calloc, realloc, posix_memalign, aligned_alloc, memalign
  size_t bytes = 0;
};

enum class AllocSource { Own, OpenCv, Library, Simulation };
constexpr int kAllocSources = 4;
const char* to_string(AllocSource s);

void alloc_counting(bool on);
AllocCounts alloc_counts();                // all sources
AllocCounts alloc_counts(AllocSource s);  // one source
long long alloc_live_bytes();
void alloc_reset();  // the counts, not the live heap
// For finding own allocations: while on, every counted Own allocation writes a backtrace
// to stderr (glibc backtrace_symbols_fd; build with -g and read it with addr2line).
void alloc_trace_own(bool on);

}  // namespace bench
