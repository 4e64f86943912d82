#include "firmware/uplink/outbox.hpp"

#include <sqlite3.h>

#include <climits>

#include "core/common/strings.hpp"

namespace firmware::uplink {
namespace {

// Resets a statement when the scope ends, whatever path returns.
struct StmtReset {
  sqlite3_stmt* s;
  ~StmtReset() {
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
  }
};

}  // namespace

Outbox::~Outbox() {
  for (sqlite3_stmt* s : {insert_, next_, delete_, defer_, undefer_, count_, earliest_}) sqlite3_finalize(s);
  if (db_ && owned_) sqlite3_close(db_);
}

core::Error<UplinkError> Outbox::db_error(const char* what) const {
  return core::fail(UplinkError::Database,
                    core::strprintf("outbox %s: %s: %s", path_.c_str(), what, db_ ? sqlite3_errmsg(db_) : "not open"));
}

UplinkStatus Outbox::exec(const char* sql) {
  char* msg = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &msg) != SQLITE_OK) {
    auto e = core::fail(UplinkError::Database, core::strprintf("outbox %s: %s: %s", path_.c_str(), sql, msg ? msg : "?"));
    sqlite3_free(msg);
    return e;
  }
  return {};
}

UplinkStatus Outbox::open(const std::string& path) {
  path_ = path;
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX, nullptr) !=
      SQLITE_OK)
    return db_error("open");
  sqlite3_busy_timeout(db_, 2000);
  return prepare();
}

UplinkStatus Outbox::open(sqlite3* shared, const std::string& path) {
  path_ = path;
  db_ = shared;
  owned_ = false;
  return prepare();
}

UplinkStatus Outbox::prepare() {
  for (const char* sql : {"PRAGMA journal_mode=WAL", "PRAGMA synchronous=FULL",
                          "CREATE TABLE IF NOT EXISTS outbox(id INTEGER PRIMARY KEY, record_id TEXT UNIQUE NOT NULL, "
                          "topic TEXT NOT NULL, priority INTEGER NOT NULL, payload BLOB NOT NULL, created INTEGER NOT NULL, "
                          "attempts INTEGER NOT NULL DEFAULT 0, next_attempt INTEGER NOT NULL)",
                          "CREATE INDEX IF NOT EXISTS outbox_order ON outbox(priority DESC, id)"})
    if (auto st = exec(sql); !st) return st;
  const std::pair<sqlite3_stmt**, const char*> stmts[] = {
      {&insert_,
       "INSERT OR IGNORE INTO outbox(record_id, topic, priority, payload, created, attempts, next_attempt) "
       "VALUES(?1, ?2, ?3, ?4, ?5, 0, ?5)"},
      {&next_,
       "SELECT id, record_id, topic, priority, payload, created, attempts FROM outbox "
       "WHERE next_attempt <= ?1 AND priority >= ?2 ORDER BY priority DESC, id LIMIT 1"},
      {&delete_, "DELETE FROM outbox WHERE id = ?1"},
      {&defer_, "UPDATE outbox SET attempts = attempts + 1, next_attempt = ?2 WHERE next_attempt <= ?1"},
      {&undefer_, "UPDATE outbox SET next_attempt = ?2 WHERE next_attempt > ?2 AND (attempts = 0 OR next_attempt > ?1)"},
      {&count_, "SELECT count(*) FROM outbox"},
      {&earliest_, "SELECT min(next_attempt) FROM outbox"},
  };
  for (auto [stmt, sql] : stmts)
    if (sqlite3_prepare_v3(db_, sql, -1, SQLITE_PREPARE_PERSISTENT, stmt, nullptr) != SQLITE_OK)
      return db_error(sql);
  return {};
}

UplinkResult<bool> Outbox::enqueue(std::string_view record_id, std::string_view topic, int priority,
                                   std::span<const uint8_t> payload, int64_t now_ms) {
  StmtReset r{insert_};
  sqlite3_bind_text(insert_, 1, record_id.data(), static_cast<int>(record_id.size()), SQLITE_STATIC);
  sqlite3_bind_text(insert_, 2, topic.data(), static_cast<int>(topic.size()), SQLITE_STATIC);
  sqlite3_bind_int(insert_, 3, priority);
  sqlite3_bind_blob(insert_, 4, payload.data(), static_cast<int>(payload.size()), SQLITE_STATIC);
  sqlite3_bind_int64(insert_, 5, now_ms);
  if (sqlite3_step(insert_) != SQLITE_DONE) return db_error("enqueue");
  return sqlite3_changes(db_) == 1;
}

UplinkResult<bool> Outbox::next_due(int64_t now_ms, OutboxRecord& out, int min_priority) {
  StmtReset r{next_};
  sqlite3_bind_int64(next_, 1, now_ms);
  sqlite3_bind_int(next_, 2, min_priority);
  const int rc = sqlite3_step(next_);
  if (rc == SQLITE_DONE) return false;
  if (rc != SQLITE_ROW) return db_error("next_due");
  out.id = sqlite3_column_int64(next_, 0);
  out.record_id.assign(reinterpret_cast<const char*>(sqlite3_column_text(next_, 1)));
  out.topic.assign(reinterpret_cast<const char*>(sqlite3_column_text(next_, 2)));
  out.priority = sqlite3_column_int(next_, 3);
  const auto* blob = static_cast<const uint8_t*>(sqlite3_column_blob(next_, 4));
  out.payload.assign(blob, blob + sqlite3_column_bytes(next_, 4));
  out.created_ms = sqlite3_column_int64(next_, 5);
  out.attempts = sqlite3_column_int(next_, 6);
  return true;
}

UplinkStatus Outbox::remove(int64_t id) {
  StmtReset r{delete_};
  sqlite3_bind_int64(delete_, 1, id);
  if (sqlite3_step(delete_) != SQLITE_DONE) return db_error("remove");
  return {};
}

UplinkStatus Outbox::defer_due(int64_t now_ms, int64_t until_ms) {
  StmtReset r{defer_};
  sqlite3_bind_int64(defer_, 1, now_ms);
  sqlite3_bind_int64(defer_, 2, until_ms);
  if (sqlite3_step(defer_) != SQLITE_DONE) return db_error("defer");
  return {};
}

UplinkStatus Outbox::undefer_after(int64_t latest_ms, int64_t now_ms) {
  StmtReset r{undefer_};
  sqlite3_bind_int64(undefer_, 1, latest_ms);
  sqlite3_bind_int64(undefer_, 2, now_ms);
  if (sqlite3_step(undefer_) != SQLITE_DONE) return db_error("undefer");
  return {};
}

UplinkResult<int64_t> Outbox::pending() {
  StmtReset r{count_};
  if (sqlite3_step(count_) != SQLITE_ROW) return db_error("count");
  return sqlite3_column_int64(count_, 0);
}

UplinkResult<int64_t> Outbox::next_attempt_ms() {
  StmtReset r{earliest_};
  if (sqlite3_step(earliest_) != SQLITE_ROW) return db_error("next attempt");
  if (sqlite3_column_type(earliest_, 0) == SQLITE_NULL) return int64_t{INT64_MAX};
  return sqlite3_column_int64(earliest_, 0);
}

}  // namespace firmware::uplink
