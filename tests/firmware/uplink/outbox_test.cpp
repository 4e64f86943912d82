// Outbox on SQLite: schema and pragmas, order (priority, then oldest), duplicate record
// ids, deferral with attempts, and survival across reopening.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <climits>
#include <string>

#include "firmware/uplink/outbox.hpp"

using namespace firmware::uplink;

namespace {

std::string db_path(const char* name) {
  const std::string p = std::string(RGBDMON_BINARY_DIR) + "/tests/" + name + "-" + std::to_string(::getpid()) + ".db";
  for (const char* suffix : {"", "-wal", "-shm"}) ::unlink((p + suffix).c_str());
  return p;
}

std::span<const uint8_t> bytes(const std::string& s) { return {reinterpret_cast<const uint8_t*>(s.data()), s.size()}; }

}  // namespace

TEST(Outbox, OrderDuplicatesDeferAndReopen) {
  const std::string path = db_path("outbox");
  {
    Outbox o;
    ASSERT_TRUE(o.open(path).ok());
    EXPECT_TRUE(*o.enqueue("a/1/summary", "rgbdmon/a/epoch", 0, bytes("e1"), 1000));
    EXPECT_TRUE(*o.enqueue("a/1/points", "rgbdmon/a/epoch", 0, bytes("p1"), 1001));
    EXPECT_TRUE(*o.enqueue("a/2/summary", "rgbdmon/a/alarm", 10, bytes("A2"), 1002));
    EXPECT_FALSE(*o.enqueue("a/1/summary", "rgbdmon/a/epoch", 0, bytes("again"), 1003));  // duplicate id
    EXPECT_EQ(*o.pending(), 3);
  }
  Outbox o;  // reopened: the queue survived
  ASSERT_TRUE(o.open(path).ok());
  OutboxRecord r;
  r.payload.reserve(64);
  ASSERT_TRUE(*o.next_due(2000, r));
  EXPECT_EQ(r.record_id, "a/2/summary");  // the alarm first
  EXPECT_EQ(r.topic, "rgbdmon/a/alarm");
  EXPECT_EQ(std::string(r.payload.begin(), r.payload.end()), "A2");
  // A failed attempt defers everything due; nothing is due before the deadline.
  ASSERT_TRUE(o.defer_due(2000, 5000).ok());
  EXPECT_FALSE(*o.next_due(4999, r));
  EXPECT_EQ(*o.next_attempt_ms(), 5000);
  ASSERT_TRUE(*o.next_due(5000, r));
  EXPECT_EQ(r.record_id, "a/2/summary");
  EXPECT_EQ(r.attempts, 1);
  ASSERT_TRUE(o.remove(r.id).ok());
  ASSERT_TRUE(*o.next_due(5000, r));
  EXPECT_EQ(r.record_id, "a/1/summary");  // then oldest first
  EXPECT_EQ(std::string(r.payload.begin(), r.payload.end()), "e1");
  ASSERT_TRUE(o.remove(r.id).ok());
  ASSERT_TRUE(*o.next_due(5000, r));
  EXPECT_EQ(r.record_id, "a/1/points");
  ASSERT_TRUE(o.remove(r.id).ok());
  EXPECT_FALSE(*o.next_due(INT64_MAX, r));
  EXPECT_EQ(*o.next_attempt_ms(), INT64_MAX);

  // The database is in WAL mode with the specified table.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &s, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)), "wal");
  sqlite3_finalize(s);
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT id, record_id, topic, priority, payload, created, attempts, next_attempt FROM outbox",
                               -1, &s, nullptr),
            SQLITE_OK);
  sqlite3_finalize(s);
  sqlite3_close(db);
}

TEST(Outbox, UnopenableDatabaseNamesThePath) {
  Outbox o;
  auto st = o.open("/nonexistent-dir/x.db");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code(), UplinkError::Database);
  EXPECT_NE(st.message().find("/nonexistent-dir/x.db"), std::string::npos) << st.message();
}

TEST(Outbox, MinimumPriority) {
  const std::string path = db_path("outbox-prio");
  Outbox o;
  ASSERT_TRUE(o.open(path).ok());
  ASSERT_TRUE(*o.enqueue("a/1/summary", "t", 0, bytes("e"), 10));
  OutboxRecord r;
  EXPECT_FALSE(*o.next_due(100, r, 10));
  ASSERT_TRUE(*o.enqueue("a/2/summary", "t", 10, bytes("A"), 20));
  ASSERT_TRUE(*o.next_due(100, r, 10));
  EXPECT_EQ(r.record_id, "a/2/summary");
}

// The clock went back (an appliance restarted with its clock behind the time the records were
// queued at, found by the power-loss trials on the simulated clock): a record never tried is
// due at once; a deferred one waits out its backoff unless that reaches beyond latest_ms.
TEST(Outbox, ClockWentBackRecordsNeverTriedAreDue) {
  const std::string path = db_path("outbox-clock");
  Outbox o;
  ASSERT_TRUE(o.open(path).ok());
  ASSERT_TRUE(*o.enqueue("a/1/summary", "t", 0, bytes("e1"), 100000));  // queued at t = 100 s
  ASSERT_TRUE(*o.enqueue("a/2/summary", "t", 0, bytes("e2"), 10000));
  ASSERT_TRUE(o.defer_due(10000, 20000).ok());  // a/2 failed at 10 s, next attempt at 20 s
  OutboxRecord r;
  // now 12 s (the clock went back from 100 s); the longest backoff is 60 s: latest 72 s
  ASSERT_TRUE(o.undefer_after(72000, 12000).ok());
  ASSERT_TRUE(*o.next_due(12000, r));
  EXPECT_EQ(r.record_id, "a/1/summary");
  EXPECT_EQ(r.attempts, 0);
  ASSERT_TRUE(o.remove(r.id).ok());
  EXPECT_FALSE(*o.next_due(12000, r)) << "a/2 waits for its backoff";
  ASSERT_TRUE(*o.next_due(20000, r));
  EXPECT_EQ(r.record_id, "a/2/summary");
}
