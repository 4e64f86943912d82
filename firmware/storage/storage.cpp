#include "firmware/storage/storage.hpp"

#include "core/common/strings.hpp"
#include "core/common/thread_scope.hpp"
#include "firmware/storage/epoch_status.hpp"

namespace firmware::storage {

namespace {

using core::fail;
using core::strprintf;

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS epochs(
  id INTEGER PRIMARY KEY, time TEXT NOT NULL, status TEXT NOT NULL, reason TEXT NOT NULL,
  features INTEGER NOT NULL, mean_dh_mm REAL, max_dh_mm REAL, lvdt_mm REAL,
  significant INTEGER NOT NULL, alarm INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS results(
  epoch_id INTEGER NOT NULL REFERENCES epochs(id) ON DELETE CASCADE, feature_id INTEGER NOT NULL,
  ref_u REAL, ref_v REAL, cur_u REAL, cur_v REAL,
  dx_mm REAL, dy_mm REAL, dh_mm REAL, d3d_mm REAL, sigma_dh_mm REAL,
  PRIMARY KEY(epoch_id, feature_id)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS events(
  id INTEGER PRIMARY KEY, time TEXT NOT NULL, level TEXT NOT NULL, source TEXT NOT NULL,
  message TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS settings(key TEXT PRIMARY KEY, value TEXT NOT NULL);
)sql";

constexpr const char* kEpochCols =
    "id, time, status, reason, features, mean_dh_mm, max_dh_mm, lvdt_mm, significant, alarm";

EpochRecord epoch_from(const SqliteStatement& s) {
  EpochRecord e;
  e.id = s.int_at(0);
  e.time = s.text_at(1);
  e.status = s.text_at(2);
  e.reason = s.text_at(3);
  e.features = s.int_at(4);
  e.mean_dh_mm = s.opt_at(5);
  e.max_dh_mm = s.opt_at(6);
  e.lvdt_mm = s.opt_at(7);
  e.significant = s.int_at(8) != 0;
  e.alarm = s.int_at(9) != 0;
  return e;
}

// Binds the columns after id (2..10) of an epoch.
void bind_epoch(SqliteStatement& s, const EpochRecord& e) {
  s.bind(2, std::string_view(e.time)).bind(3, std::string_view(e.status)).bind(4, std::string_view(e.reason));
  s.bind(5, e.features).bind(6, e.mean_dh_mm).bind(7, e.max_dh_mm).bind(8, e.lvdt_mm);
  s.bind(9, std::int64_t(e.significant)).bind(10, std::int64_t(e.alarm));
}

}  // namespace

Storage::~Storage() { close(); }

void Storage::close() {
  for (SqliteStatement* s : {&add_epoch_, &update_epoch_, &get_epoch_, &recent_epochs_, &count_epochs_, &add_result_,
                             &largest_results_, &count_results_, &add_event_, &recent_events_, &get_setting_,
                             &set_setting_})
    s->finalize();
  if (db_) sqlite3_close(db_);
  db_ = nullptr;
}

StorageStatus Storage::sql_error(const char* what) {
  if (db_ && sqlite3_errcode(db_) == SQLITE_INTERRUPT && deadline_ && deadline_->expired())
    return fail(StorageError::TimeLimit, strprintf("%s: %s: time limit %lld ms reached (statement interrupted)",
                                                   file_.c_str(), what, deadline_->limit_ms()));
  return fail(StorageError::Sql, strprintf("%s: %s: %s", file_.c_str(), what, db_ ? sqlite3_errmsg(db_) : "closed"));
}

StorageStatus Storage::exec(const char* sql, const char* what) {
  const core::LibraryScope sqlite_scope;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, nullptr) != SQLITE_OK) return sql_error(what);
  return {};
}

StorageStatus Storage::done(SqliteStatement& s, const char* what) {
  const int rc = s.step();
  s.reset();
  if (rc != SQLITE_DONE) return sql_error(what);
  return {};
}

void Storage::set_deadline(const core::Deadline* deadline) {
  deadline_ = deadline;
  if (db_) sqlite3_progress_handler(db_, deadline ? 100 : 0, deadline ? &Storage::progress : nullptr, this);
}

int Storage::progress(void* storage) {
  const auto* d = static_cast<const Storage*>(storage)->deadline_;
  return d && d->expired() ? 1 : 0;
}

StorageStatus Storage::open(const std::filesystem::path& db_file) {
  close();
  file_ = db_file;
  if (sqlite3_open_v2(db_file.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    StorageStatus st = fail(StorageError::Open, strprintf("%s: cannot open the database: %s", db_file.c_str(),
                                                          db_ ? sqlite3_errmsg(db_) : "out of memory"));
    close();
    return st;
  }
  sqlite3_busy_timeout(db_, 5000);  // the uplink and an attached console share the file
  // cache_size: SQLite's page cache is bounded at 512 KiB (filled during the first epochs;
  // after that the heap stays flat; the default of 2 MB took ~6 epochs to fill).
  if (auto st = exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON; "
                     "PRAGMA cache_size=-512;", "pragmas");
      !st)
    return st;
  if (auto st = exec(kSchema, "create tables"); !st) return st;
  const std::string get_epoch = strprintf("SELECT %s FROM epochs WHERE id=?1", kEpochCols);
  const std::string recent = strprintf("SELECT %s FROM epochs ORDER BY id DESC LIMIT ?1", kEpochCols);
  const struct {
    SqliteStatement* s;
    const char* sql;
  } stmts[] = {
      {&add_epoch_,
       "INSERT INTO epochs(id, time, status, reason, features, mean_dh_mm, max_dh_mm, lvdt_mm, significant, alarm) "
       "VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)"},
      {&update_epoch_,
       "UPDATE epochs SET time=?2, status=?3, reason=?4, features=?5, mean_dh_mm=?6, max_dh_mm=?7, lvdt_mm=?8, "
       "significant=?9, alarm=?10 WHERE id=?1"},
      {&get_epoch_, get_epoch.c_str()},
      {&recent_epochs_, recent.c_str()},
      {&count_epochs_, "SELECT count(*) FROM epochs"},
      {&add_result_,
       "INSERT OR REPLACE INTO results(epoch_id, feature_id, ref_u, ref_v, cur_u, cur_v, dx_mm, dy_mm, dh_mm, "
       "d3d_mm, sigma_dh_mm) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)"},
      {&largest_results_,
       "SELECT feature_id, ref_u, ref_v, cur_u, cur_v, dx_mm, dy_mm, dh_mm, d3d_mm, sigma_dh_mm FROM results "
       "WHERE epoch_id=?1 ORDER BY abs(dh_mm) DESC LIMIT ?2"},
      {&count_results_, "SELECT count(*) FROM results WHERE epoch_id=?1"},
      {&add_event_, "INSERT INTO events(time, level, source, message) VALUES(?1, ?2, ?3, ?4)"},
      {&recent_events_, "SELECT id, time, level, source, message FROM events ORDER BY id DESC LIMIT ?1"},
      {&get_setting_, "SELECT value FROM settings WHERE key=?1"},
      {&set_setting_, "INSERT OR REPLACE INTO settings(key, value) VALUES(?1, ?2)"},
  };
  for (const auto& st : stmts)
    if (st.s->prepare(db_, st.sql) != SQLITE_OK) return sql_error("prepare");
  return {};
}

StorageResult<std::int64_t> Storage::add_epoch(const EpochRecord& e) {
  if (e.id > 0) add_epoch_.bind(1, e.id);
  else add_epoch_.bind(1, std::optional<double>());  // NULL = next rowid
  bind_epoch(add_epoch_, e);
  if (auto st = done(add_epoch_, "add epoch"); !st) return st.error();
  return std::int64_t(sqlite3_last_insert_rowid(db_));
}

StorageStatus Storage::update_epoch(const EpochRecord& e) {
  update_epoch_.bind(1, e.id);
  bind_epoch(update_epoch_, e);
  if (auto st = done(update_epoch_, "update epoch"); !st) return st;
  if (sqlite3_changes(db_) == 0)
    return fail(StorageError::NotFound, strprintf("%s: no epoch %lld", file_.c_str(), (long long)e.id));
  return {};
}

StorageResult<EpochRecord> Storage::epoch(std::int64_t id) {
  get_epoch_.bind(1, id);
  const int rc = get_epoch_.step();
  if (rc == SQLITE_DONE) {
    get_epoch_.reset();
    return fail(StorageError::NotFound, strprintf("no epoch %lld", (long long)id));
  }
  if (rc != SQLITE_ROW) {
    get_epoch_.reset();
    return sql_error("read epoch").error();
  }
  EpochRecord e = epoch_from(get_epoch_);
  get_epoch_.reset();
  return e;
}

StorageStatus Storage::recent_epochs(size_t limit, std::vector<EpochRecord>& out) {
  out.clear();
  recent_epochs_.bind(1, std::int64_t(limit));
  int rc;
  while ((rc = recent_epochs_.step()) == SQLITE_ROW) out.push_back(epoch_from(recent_epochs_));
  recent_epochs_.reset();
  if (rc != SQLITE_DONE) return sql_error("list epochs");
  return {};
}

StorageResult<std::int64_t> Storage::epoch_count() {
  const int rc = count_epochs_.step();
  const std::int64_t n = count_epochs_.int_at(0);
  count_epochs_.reset();
  if (rc != SQLITE_ROW) return sql_error("count epochs").error();
  return n;
}

StorageStatus Storage::begin() { return exec("BEGIN IMMEDIATE", "begin"); }

StorageStatus Storage::commit() {
  // After an I/O error SQLite may have rolled the transaction back itself; what came after
  // it was then committed statement by statement.
  if (sqlite3_get_autocommit(db_)) return {};
  if (auto st = exec("COMMIT", "commit"); !st) {
    rollback();
    return st;
  }
  return {};
}

void Storage::rollback() {
  if (db_ && !sqlite3_get_autocommit(db_)) (void)exec("ROLLBACK", "rollback");
}

StorageStatus Storage::add_results(std::int64_t epoch, std::span<const ResultRow> rows) {
  if (auto st = exec("SAVEPOINT results", "begin results"); !st) return st;
  for (const ResultRow& r : rows) {
    add_result_.bind(1, epoch).bind(2, r.feature_id).bind(3, r.ref_u).bind(4, r.ref_v).bind(5, r.cur_u);
    add_result_.bind(6, r.cur_v).bind(7, r.dx_mm).bind(8, r.dy_mm).bind(9, r.dh_mm).bind(10, r.d3d_mm);
    add_result_.bind(11, r.sigma_dh_mm);
    if (auto st = done(add_result_, "add results"); !st) {
      (void)exec("ROLLBACK TO results; RELEASE results", "rollback");  // the first error is the one reported
      return st;
    }
  }
  return exec("RELEASE results", "commit results");
}

StorageStatus Storage::largest_results(std::int64_t epoch, size_t limit, std::vector<ResultRow>& out) {
  out.clear();
  largest_results_.bind(1, epoch).bind(2, std::int64_t(limit));
  int rc;
  while ((rc = largest_results_.step()) == SQLITE_ROW) {
    const auto& s = largest_results_;
    out.push_back(ResultRow{s.int_at(0), s.real_at(1), s.real_at(2), s.real_at(3), s.real_at(4), s.real_at(5),
                            s.real_at(6), s.real_at(7), s.real_at(8), s.real_at(9)});
  }
  largest_results_.reset();
  if (rc != SQLITE_DONE) return sql_error("read results");
  return {};
}

StorageResult<std::int64_t> Storage::result_count(std::int64_t epoch) {
  count_results_.bind(1, epoch);
  const int rc = count_results_.step();
  const std::int64_t n = count_results_.int_at(0);
  count_results_.reset();
  if (rc != SQLITE_ROW) return sql_error("count results").error();
  return n;
}

StorageStatus Storage::add_event(const EventRecord& e) {
  add_event_.bind(1, std::string_view(e.time)).bind(2, std::string_view(e.level));
  add_event_.bind(3, std::string_view(e.source)).bind(4, std::string_view(e.message));
  return done(add_event_, "add event");
}

StorageStatus Storage::recent_events(size_t limit, std::vector<EventRecord>& out) {
  out.clear();
  recent_events_.bind(1, std::int64_t(limit));
  int rc;
  while ((rc = recent_events_.step()) == SQLITE_ROW) {
    const auto& s = recent_events_;
    out.push_back(EventRecord{s.int_at(0), s.text_at(1), s.text_at(2), s.text_at(3), s.text_at(4)});
  }
  recent_events_.reset();
  if (rc != SQLITE_DONE) return sql_error("list events");
  return {};
}

StorageResult<std::int64_t> Storage::reference() {
  get_setting_.bind(1, std::string_view("reference_epoch"));
  const int rc = get_setting_.step();
  const std::int64_t id = rc == SQLITE_ROW ? get_setting_.int_at(0) : 0;
  get_setting_.reset();
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) return sql_error("read reference").error();
  return id;
}

StorageStatus Storage::set_reference(std::int64_t id) {
  auto e = epoch(id);
  if (!e) return e.error();
  if (e->status == to_string(EpochStatus::Failed) || e->status == to_string(EpochStatus::Cancelled))
    return fail(StorageError::Refused, strprintf("epoch %lld %s (%s): it cannot be the reference", (long long)id,
                                                 e->status.c_str(), e->reason.c_str()));
  const std::string v = std::to_string(id);
  set_setting_.bind(1, std::string_view("reference_epoch")).bind(2, std::string_view(v));
  return done(set_setting_, "set reference");
}

StorageResult<std::string> Storage::pragma(const char* name) {
  SqliteStatement s;
  if (s.prepare(db_, strprintf("PRAGMA %s", name).c_str()) != SQLITE_OK) return sql_error("pragma").error();
  if (s.step() != SQLITE_ROW) return sql_error("pragma").error();
  return s.text_at(0);
}

StorageStatus Storage::quick_check() {
  auto r = pragma("quick_check");
  if (!r) return r.error();
  if (*r != "ok") return fail(StorageError::Sql, strprintf("%s: quick_check: %s", file_.c_str(), r->c_str()));
  return {};
}

}  // namespace firmware::storage
