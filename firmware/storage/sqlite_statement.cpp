#include "firmware/storage/sqlite_statement.hpp"

#include "core/common/thread_scope.hpp"

namespace firmware::storage {

SqliteStatement::~SqliteStatement() { finalize(); }

int SqliteStatement::prepare(sqlite3* db, const char* sql) {
  finalize();
  const core::LibraryScope sqlite_scope;
  return sqlite3_prepare_v3(db, sql, -1, SQLITE_PREPARE_PERSISTENT, &s_, nullptr);
}

void SqliteStatement::finalize() {
  if (s_) sqlite3_finalize(s_);
  s_ = nullptr;
}

void SqliteStatement::ready() {
  if (used_) reset();
}

void SqliteStatement::reset() {
  const core::LibraryScope sqlite_scope;
  sqlite3_reset(s_);
  sqlite3_clear_bindings(s_);
  used_ = false;
}

SqliteStatement& SqliteStatement::bind(int i, std::int64_t v) {
  ready();
  sqlite3_bind_int64(s_, i, v);
  return *this;
}

SqliteStatement& SqliteStatement::bind(int i, double v) {
  ready();
  sqlite3_bind_double(s_, i, v);
  return *this;
}

SqliteStatement& SqliteStatement::bind(int i, std::optional<double> v) {
  ready();
  if (v) sqlite3_bind_double(s_, i, *v);
  else sqlite3_bind_null(s_, i);
  return *this;
}

SqliteStatement& SqliteStatement::bind(int i, std::string_view v) {
  ready();
  const core::LibraryScope sqlite_scope;  // SQLITE_TRANSIENT: SQLite copies the text
  sqlite3_bind_text(s_, i, v.data(), int(v.size()), SQLITE_TRANSIENT);
  return *this;
}

int SqliteStatement::step() {
  used_ = true;
  const core::LibraryScope sqlite_scope;
  return sqlite3_step(s_);
}

std::int64_t SqliteStatement::int_at(int i) const { return sqlite3_column_int64(s_, i); }
double SqliteStatement::real_at(int i) const { return sqlite3_column_double(s_, i); }
std::optional<double> SqliteStatement::opt_at(int i) const {
  if (sqlite3_column_type(s_, i) == SQLITE_NULL) return std::nullopt;
  return sqlite3_column_double(s_, i);
}
std::string SqliteStatement::text_at(int i) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(s_, i));
  return p ? std::string(p, size_t(sqlite3_column_bytes(s_, i))) : std::string();
}

}  // namespace firmware::storage
