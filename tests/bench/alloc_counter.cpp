#include "alloc_counter.hpp"

#include <dlfcn.h>
#include <execinfo.h>
#include <malloc.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <new>

#include "core/common/opencv_scope.hpp"
#include "hal/sim/simulation_scope.hpp"

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void __libc_free(void*);
}

namespace {

using bench::AllocSource;

struct Counter {
  std::atomic<size_t> news{0}, mallocs{0}, bytes{0};
};
std::atomic<bool> g_on{false}, g_trace{false};
Counter g_count[bench::kAllocSources];
std::atomic<long long> g_live{0};
thread_local bool t_in_trace = false;

// OpenCV's own worker threads (cv::parallel_for_; Debian's OpenCV runs them on TBB) run only
// OpenCV code, outside the scopes of the calling thread: a thread whose outermost frame
// (below libc's thread start) lies in an OpenCV or TBB library is OpenCV's (the project
// does not use TBB). Decided once per thread, from the bottom of its stack.
bool on_opencv_thread() {
  thread_local int kind = 0;  // 0 not decided, 1 OpenCV's, 2 another thread
  if (kind == 0) {
    void* frames[64];
    t_in_trace = true;
    const int n = backtrace(frames, 64);
    t_in_trace = false;
    kind = 2;
    for (int i = n - 1; n < 64 && i >= 0; --i) {  // a full buffer did not reach the bottom
      Dl_info info;
      if (!dladdr(frames[i], &info) || !info.dli_fname || std::strstr(info.dli_fname, "libc.so")) continue;
      if (std::strstr(info.dli_fname, "libopencv") || std::strstr(info.dli_fname, "libtbb")) kind = 1;
      break;
    }
  }
  return kind == 1;
}

AllocSource source() {
  if (hal::sim::SimulationScope::active()) return AllocSource::Simulation;
  if (core::OpenCvScope::active() || on_opencv_thread()) return AllocSource::OpenCv;
  if (core::LibraryScope::active()) return AllocSource::Library;
  return AllocSource::Own;
}

void trace() {
  if (t_in_trace) return;  // backtrace() may allocate the first time (it loads libgcc_s)
  t_in_trace = true;
  void* frames[24];
  const int n = backtrace(frames, 24);
  static const char sep[] = "-- own allocation:\n";
  (void)!write(2, sep, sizeof sep - 1);
  backtrace_symbols_fd(frames, n, 2);
  t_in_trace = false;
}

// p was just allocated (n bytes asked for) by operator new (is_new) or the malloc family.
void* note(void* p, size_t n, bool is_new) {
  if (!p) return p;
  g_live.fetch_add(static_cast<long long>(malloc_usable_size(p)), std::memory_order_relaxed);
  if (g_on.load(std::memory_order_relaxed) && !t_in_trace) {
    const AllocSource s = source();
    Counter& c = g_count[int(s)];
    (is_new ? c.news : c.mallocs).fetch_add(1, std::memory_order_relaxed);
    c.bytes.fetch_add(n, std::memory_order_relaxed);
    if (s == AllocSource::Own && g_trace.load(std::memory_order_relaxed)) trace();
  }
  return p;
}

void release(void* p) {
  if (!p) return;
  g_live.fetch_sub(static_cast<long long>(malloc_usable_size(p)), std::memory_order_relaxed);
  __libc_free(p);
}

void* raw(size_t n, size_t align) {
  return align > alignof(std::max_align_t) ? __libc_memalign(align, n) : __libc_malloc(n);
}

void* new_impl(size_t n, size_t align = 0) {
  void* p = note(raw(n ? n : 1, align), n, true);
  if (!p) throw std::bad_alloc();
  return p;
}

}  // namespace

namespace bench {
const char* to_string(AllocSource s) {
  switch (s) {
    case AllocSource::Own: return "own";
    case AllocSource::OpenCv: return "OpenCV internal";
    case AllocSource::Library: return "C libraries (SQLite, mbedTLS)";
    case AllocSource::Simulation: return "simulated devices";
  }
  return "?";
}
void alloc_counting(bool on) { g_on.store(on); }
AllocCounts alloc_counts(AllocSource s) {
  const Counter& c = g_count[int(s)];
  return {c.news.load(), c.mallocs.load(), c.bytes.load()};
}
AllocCounts alloc_counts() {
  AllocCounts all;
  for (int i = 0; i < kAllocSources; ++i) {
    const AllocCounts c = alloc_counts(AllocSource(i));
    all.news += c.news;
    all.mallocs += c.mallocs;
    all.bytes += c.bytes;
  }
  return all;
}
long long alloc_live_bytes() { return g_live.load(); }
void alloc_reset() {
  for (auto& c : g_count) c.news = c.mallocs = c.bytes = 0;
}
void alloc_trace_own(bool on) {
  if (on) {  // load what backtrace() needs before tracing starts
    void* f[2];
    t_in_trace = true;
    backtrace(f, 2);
    t_in_trace = false;
  }
  g_trace.store(on);
}
}  // namespace bench

extern "C" {
void* malloc(size_t n) { return note(__libc_malloc(n), n, false); }
void* calloc(size_t a, size_t b) { return note(__libc_calloc(a, b), a * b, false); }
void* realloc(void* p, size_t n) {
  if (p) g_live.fetch_sub(static_cast<long long>(malloc_usable_size(p)), std::memory_order_relaxed);
  void* q = __libc_realloc(p, n);
  if (!q && p && n) {  // failed: p is still allocated
    g_live.fetch_add(static_cast<long long>(malloc_usable_size(p)), std::memory_order_relaxed);
    return q;
  }
  return note(q, n, false);
}
void free(void* p) { release(p); }
int posix_memalign(void** out, size_t align, size_t n) {
  void* p = note(__libc_memalign(align, n), n, false);
  if (!p) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void* aligned_alloc(size_t align, size_t n) { return note(__libc_memalign(align, n), n, false); }
void* memalign(size_t align, size_t n) { return note(__libc_memalign(align, n), n, false); }
}

void* operator new(size_t n) { return new_impl(n); }
void* operator new[](size_t n) { return new_impl(n); }
void* operator new(size_t n, std::align_val_t a) { return new_impl(n, size_t(a)); }
void* operator new[](size_t n, std::align_val_t a) { return new_impl(n, size_t(a)); }
void* operator new(size_t n, const std::nothrow_t&) noexcept { return note(__libc_malloc(n ? n : 1), n, true); }
void* operator new[](size_t n, const std::nothrow_t&) noexcept { return note(__libc_malloc(n ? n : 1), n, true); }
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, size_t) noexcept { release(p); }
void operator delete[](void* p, size_t) noexcept { release(p); }
void operator delete(void* p, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { release(p); }
