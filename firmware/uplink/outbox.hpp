#pragma once
// Outbox: the store-and-forward queue in the appliance's SQLite database (WAL journal,
// synchronous=FULL, so a record survives power loss once enqueue() returned).
//   outbox(id INTEGER PRIMARY KEY, record_id TEXT UNIQUE, topic, priority, payload BLOB,
//          created, attempts, next_attempt)      -- times in ms since 1970
//   outbox_delivery(id = 1, last_ms)             -- when the broker last acknowledged one
// Order of sending: highest priority first (alarms), then oldest (lowest id) first.
// A record leaves only by remove(), which the uplink calls after the broker's PUBACK.
// Statements are prepared once in open(); next_due() copies into the caller's buffers.
#include <climits>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/uplink/uplink_error.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace firmware::uplink {

// What `status` shows of an outbox it does not own (Outbox::peek).
struct OutboxSnapshot {
  int64_t depth = 0;             // records waiting
  int64_t last_delivery_ms = 0;  // 0 = none stored
};

struct OutboxRecord {
  int64_t id = 0;
  std::string record_id;
  std::string topic;
  int priority = 0;
  std::vector<uint8_t> payload;  // reserve() it to the largest record at start-up
  int64_t created_ms = 0;
  int attempts = 0;
};

class Outbox {
 public:
  Outbox() = default;
  ~Outbox();
  Outbox(const Outbox&) = delete;
  Outbox& operator=(const Outbox&) = delete;

  UplinkStatus open(const std::string& path);
  // On the appliance's own connection (Storage::handle(); not closed here): the records
  // then join the storage's transactions (Storage::begin/commit). `path` names it in errors.
  UplinkStatus open(sqlite3* shared, const std::string& path);

  // false if a record with this record_id is already queued (a duplicate is dropped).
  UplinkResult<bool> enqueue(std::string_view record_id, std::string_view topic, int priority,
                             std::span<const uint8_t> payload, int64_t now_ms);
  // The next record due at now_ms (next_attempt <= now_ms) with at least min_priority.
  UplinkResult<bool> next_due(int64_t now_ms, OutboxRecord& out, int min_priority = INT_MIN);
  UplinkStatus remove(int64_t id);
  // The broker acknowledged a record at now_ms (kept across restarts: the BeagleBone's
  // cycle runs once per wake); last_delivery_ms() reads it back (0 = never).
  UplinkStatus delivered(int64_t now_ms);
  UplinkResult<int64_t> last_delivery_ms();
  // After a failed attempt: every due record gets attempts + 1 and next_attempt = until_ms
  // (the queue keeps its order).
  UplinkStatus defer_due(int64_t now_ms, int64_t until_ms);
  // Records whose next attempt is later than latest_ms become due at now_ms: a deferral
  // that far ahead only comes from a clock that went back since. So does a record never
  // attempted whose next attempt (its queueing time) is later than now_ms: it is due now.
  UplinkStatus undefer_after(int64_t latest_ms, int64_t now_ms);
  UplinkResult<int64_t> pending();
  // Earliest next_attempt of any record (INT64_MAX if empty): when to wake the link.
  UplinkResult<int64_t> next_attempt_ms();

  // The outbox of the database at `path` as it is, read-only (no table is created, nothing
  // written, no lock held after it returns): for a console whose process does not run the
  // cycle. A database locked by a writer for longer than busy_ms is a Busy error; a
  // database without an outbox yet has depth 0.
  static UplinkResult<OutboxSnapshot> peek(const std::string& path, int busy_ms);

 private:
  UplinkStatus exec(const char* sql);
  core::Error<UplinkError> db_error(const char* what) const;

  UplinkStatus prepare();

  sqlite3* db_ = nullptr;
  bool owned_ = true;
  std::string path_;
  sqlite3_stmt* insert_ = nullptr;
  sqlite3_stmt* next_ = nullptr;
  sqlite3_stmt* delete_ = nullptr;
  sqlite3_stmt* defer_ = nullptr;
  sqlite3_stmt* undefer_ = nullptr;
  sqlite3_stmt* count_ = nullptr;
  sqlite3_stmt* earliest_ = nullptr;
  sqlite3_stmt* delivered_ = nullptr;
  sqlite3_stmt* last_delivery_ = nullptr;
};

}  // namespace firmware::uplink
