// The per-epoch writes of the storage (raw ring with eviction, epoch row, results, event)
// make no heap allocation of their own after warm-up: operator new is replaced in this
// test binary and counted around them. (SQLite's own malloc is not operator new.)
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "firmware/storage/raw_ring.hpp"
#include "firmware/storage/storage.hpp"
#include "temp_dir.hpp"

namespace {
std::atomic<long> g_news{0};
}

// Never inlined (as in tests/core/console/line_editing_test.cpp): inlined, g++ 12 sees
// malloc's pointer reach operator delete in the callers, a false -Wmismatched-new-delete.
__attribute__((noinline)) void* operator new(std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
__attribute__((noinline)) void* operator new[](std::size_t n) { return operator new(n); }
__attribute__((noinline)) void operator delete(void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete[](void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, std::size_t) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace firmware::storage;

TEST(StorageAllocations, PerEpochWritesMakeNoHeapAllocation) {
  TempDir dir("storage-alloc");
  Storage db;
  ASSERT_TRUE(db.open(dir.path / Storage::kFileName));
  RawRing ring;
  ASSERT_TRUE(ring.open(dir.path / "raw", 20000, 16));
  ring.protect(1);
  const std::string image(4000, 'i'), scan(2000, 's');
  std::vector<ResultRow> rows(200);
  EpochRecord e;
  e.time = "2026-06-01T10:00:00.000000Z";  // longer than the small-string buffer
  e.status = "ok";
  e.reason.reserve(64);
  EventRecord ev{0, e.time, "info", "cycle", "epoch stored, queued for the uplink"};
  long worst = 0;
  for (std::int64_t id = 1; id <= 12; ++id) {
    const long before = g_news.load();
    e.id = id;
    ASSERT_TRUE(db.add_epoch(e));
    ASSERT_TRUE(ring.store(id, "image.jpg", image));
    ASSERT_TRUE(ring.store(id, "scan.ply", scan));
    ASSERT_TRUE(db.add_results(id, rows));
    e.features = 200;
    ASSERT_TRUE(db.update_epoch(e));
    ASSERT_TRUE(db.add_event(ev));
    const long calls = g_news.load() - before;
    if (id > 2) worst = std::max(worst, calls);  // epochs 1-2 are the warm-up
  }
  EXPECT_TRUE(ring.has(1));   // the reference survived the evictions
  EXPECT_FALSE(ring.has(2));  // which did happen
  EXPECT_EQ(worst, 0) << "operator new calls in one epoch's storage writes";
}
