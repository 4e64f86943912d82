#pragma once
// The appliance database: one SQLite file in the data directory, journal_mode=WAL and
// synchronous=FULL, so a committed row survives a power cut at any instant. Tables epochs,
// results, events and settings (the reference epoch); the uplink keeps its own outbox
// table in the same file (it opens the file itself; see handle()). Statements are prepared
// once in open(); list queries fill caller-owned vectors that the caller reserves.
#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/common/deadline.hpp"
#include "firmware/storage/records.hpp"
#include "firmware/storage/sqlite_statement.hpp"
#include "firmware/storage/storage_error.hpp"

namespace firmware::storage {

class Storage {
 public:
  static constexpr const char* kFileName = "rgbdmon.db";

  Storage() = default;
  ~Storage();
  Storage(const Storage&) = delete;
  Storage& operator=(const Storage&) = delete;

  // Creates the file and the tables when absent.
  StorageStatus open(const std::filesystem::path& db_file);
  void close();
  bool is_open() const { return db_ != nullptr; }
  const std::filesystem::path& file() const { return file_; }
  sqlite3* handle() { return db_; }

  StorageResult<std::int64_t> add_epoch(const EpochRecord& e);  // returns the id
  StorageStatus update_epoch(const EpochRecord& e);             // NotFound when absent
  StorageResult<EpochRecord> epoch(std::int64_t id);            // NotFound when absent
  StorageStatus recent_epochs(size_t limit, std::vector<EpochRecord>& out);  // newest first
  StorageResult<std::int64_t> epoch_count();

  // One transaction around several writes, the outbox's too when it shares this connection
  // (Outbox::open(handle(), ...)): the cycle stores an epoch, its results, its reference
  // setting and its uplink records together, so a power cut leaves all of them or none.
  StorageStatus begin();   // BEGIN IMMEDIATE
  StorageStatus commit();  // a failed COMMIT rolls back
  void rollback();
  // Once *deadline has passed, statements are interrupted (SQLite's progress handler, every
  // 100 virtual-machine instructions) and fail with StorageError::TimeLimit; the caller rolls
  // its transaction back. nullptr = no limit. *deadline must outlive the setting.
  void set_deadline(const core::Deadline* deadline);

  // All rows of one epoch in one transaction, or in a savepoint inside begin()..commit()
  // (replaces rows of the same feature ids).
  StorageStatus add_results(std::int64_t epoch, std::span<const ResultRow> rows);
  // The `limit` rows with the largest |dh|.
  StorageStatus largest_results(std::int64_t epoch, size_t limit, std::vector<ResultRow>& out);
  StorageResult<std::int64_t> result_count(std::int64_t epoch);

  StorageStatus add_event(const EventRecord& e);
  StorageStatus recent_events(size_t limit, std::vector<EventRecord>& out);  // newest first

  StorageResult<std::int64_t> reference();  // 0 = none set
  // The epoch must exist and must not have failed.
  StorageStatus set_reference(std::int64_t id);

  // PRAGMA value as text, e.g. pragma("journal_mode") == "wal".
  StorageResult<std::string> pragma(const char* name);
  StorageStatus quick_check();

 private:
  StorageStatus exec(const char* sql, const char* what);
  StorageStatus sql_error(const char* what);
  StorageStatus done(SqliteStatement& s, const char* what);
  static int progress(void* storage);  // SQLite's progress handler: nonzero = interrupt

  sqlite3* db_ = nullptr;
  std::filesystem::path file_;
  const core::Deadline* deadline_ = nullptr;
  SqliteStatement add_epoch_, update_epoch_, get_epoch_, recent_epochs_, count_epochs_;
  SqliteStatement add_result_, largest_results_, count_results_;
  SqliteStatement add_event_, recent_events_;
  SqliteStatement get_setting_, set_setting_;
};

}  // namespace firmware::storage
