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
  for (sqlite3_stmt* s : {insert_, next_, delete_, defer_, undefer_, count_, earliest_, delivered_, last_delivery_})
    sqlite3_finalize(s);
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
                          "CREATE INDEX IF NOT EXISTS outbox_order ON outbox(priority DESC, id)",
                          "CREATE TABLE IF NOT EXISTS outbox_delivery(id INTEGER PRIMARY KEY CHECK (id = 1), "
                          "last_ms INTEGER NOT NULL)"})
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
      {&delivered_, "INSERT OR REPLACE INTO outbox_delivery(id, last_ms) VALUES(1, ?1)"},
      {&last_delivery_, "SELECT last_ms FROM outbox_delivery WHERE id = 1"},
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

UplinkStatus Outbox::delivered(int64_t now_ms) {
  StmtReset r{delivered_};
  sqlite3_bind_int64(delivered_, 1, now_ms);
  if (sqlite3_step(delivered_) != SQLITE_DONE) return db_error("delivered");
  return {};
}

UplinkResult<int64_t> Outbox::last_delivery_ms() {
  StmtReset r{last_delivery_};
  const int rc = sqlite3_step(last_delivery_);
  if (rc == SQLITE_DONE) return int64_t{0};
  if (rc != SQLITE_ROW) return db_error("last delivery");
  return sqlite3_column_int64(last_delivery_, 0);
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

UplinkResult<OutboxSnapshot> Outbox::peek(const std::string& path, int busy_ms) {
  sqlite3* db = nullptr;
  struct Close {
    sqlite3*& db;
    ~Close() { sqlite3_close(db); }
  } close{db};
  const auto error = [&](const char* what) -> core::Error<UplinkError> {
    const int rc = db ? sqlite3_errcode(db) : SQLITE_CANTOPEN;
    const bool busy = rc == SQLITE_BUSY || rc == SQLITE_LOCKED;
    return {busy ? UplinkError::Busy : UplinkError::Database,
            core::strprintf("outbox %s: %s: %s", path.c_str(), what, db ? sqlite3_errmsg(db) : "cannot open")};
  };
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK)
    return error("open");
  sqlite3_busy_timeout(db, busy_ms);
  OutboxSnapshot snap;
  // One read transaction for both (a consistent snapshot); a table not there yet reads as empty.
  const auto value = [&](const char* table, const char* sql, int64_t& out) -> UplinkStatus {
    sqlite3_stmt* st = nullptr;
    sqlite3_stmt* probe = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?1", -1, &probe,
                           nullptr) != SQLITE_OK)
      return error("schema");
    sqlite3_bind_text(probe, 1, table, -1, SQLITE_STATIC);
    const int found = sqlite3_step(probe);
    sqlite3_finalize(probe);
    if (found == SQLITE_DONE) return {};
    if (found != SQLITE_ROW) return error("schema");
    if (sqlite3_prepare_v2(db, sql, -1, &st, nullptr) != SQLITE_OK) return error(sql);
    const int rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) out = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    if (rc != SQLITE_ROW && rc != SQLITE_DONE) return error(sql);
    return {};
  };
  if (sqlite3_exec(db, "BEGIN", nullptr, nullptr, nullptr) != SQLITE_OK) return error("begin");
  auto st = value("outbox", "SELECT count(*) FROM outbox", snap.depth);
  if (st) st = value("outbox_delivery", "SELECT last_ms FROM outbox_delivery WHERE id = 1", snap.last_delivery_ms);
  sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr);
  if (!st) return st.error();
  return snap;
}

}  // namespace firmware::uplink
