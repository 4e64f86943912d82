// The epoch's transaction (Storage::begin/commit with the outbox on the storage's
// connection): a process killed before the commit leaves neither the epoch, its results
// nor its outbox record; killed after it, all three are there. The kill is a real SIGKILL
// of a child process in the middle of its writes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "firmware/storage/storage.hpp"
#include "firmware/uplink/outbox.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;
using namespace firmware;

namespace {

// In a child: one epoch with results and an outbox record in one transaction; SIGKILL
// itself before or after the commit.
void child_writes(const fs::path& file, bool commit) {
  storage::Storage db;
  uplink::Outbox outbox;
  if (!db.open(file) || !outbox.open(db.handle(), file.string()) || !db.begin()) ::_exit(2);
  auto id = db.add_epoch({0, "2026-06-01T10:00:00Z", "ok", "", 2, 0.1, 0.2, 1.0, false, false});
  const storage::ResultRow rows[] = {{1, 1, 1, 1, 1, 0, 0, 0.1, 0.1, 0.01}, {2, 2, 2, 2, 2, 0, 0, 0.2, 0.2, 0.01}};
  const std::uint8_t payload[] = {1, 2, 3};
  if (!id || !db.add_results(*id, rows) || !outbox.enqueue("a/1/summary", "rgbdmon/a/epoch", 0, payload, 1)) ::_exit(3);
  if (commit && !db.commit()) ::_exit(4);
  ::kill(::getpid(), SIGKILL);
}

struct Counts {
  std::int64_t epochs = -1, results = -1, outbox = -1;
};

Counts counts(const fs::path& file) {
  storage::Storage db;
  uplink::Outbox outbox;
  Counts c;
  if (!db.open(file) || !outbox.open(db.handle(), file.string())) return c;
  if (auto n = db.epoch_count()) c.epochs = *n;
  if (auto n = db.result_count(1)) c.results = *n;
  if (auto n = outbox.pending()) c.outbox = *n;
  EXPECT_TRUE(db.quick_check());
  return c;
}

int run_child(const fs::path& file, bool commit) {
  const pid_t pid = ::fork();
  if (pid == 0) child_writes(file, commit);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status) ? WTERMSIG(status) : 100 + WEXITSTATUS(status);
}

}  // namespace

TEST(EpochTransaction, KilledBeforeTheCommitLeavesNothing) {
  TempDir dir("tx-before");
  const fs::path file = dir.path / "rgbdmon.db";
  ASSERT_EQ(run_child(file, false), SIGKILL);
  const Counts c = counts(file);
  EXPECT_EQ(c.epochs, 0);
  EXPECT_EQ(c.results, 0);
  EXPECT_EQ(c.outbox, 0);
}

TEST(EpochTransaction, KilledAfterTheCommitKeepsAll) {
  TempDir dir("tx-after");
  const fs::path file = dir.path / "rgbdmon.db";
  ASSERT_EQ(run_child(file, true), SIGKILL);
  const Counts c = counts(file);
  EXPECT_EQ(c.epochs, 1);
  EXPECT_EQ(c.results, 2);
  EXPECT_EQ(c.outbox, 1);
}

TEST(EpochTransaction, ResultsNestAsASavepointAndStandAloneStillCommit) {
  TempDir dir("tx-nest");
  storage::Storage db;
  ASSERT_TRUE(db.open(dir.path / "rgbdmon.db"));
  auto id = db.add_epoch({0, "2026-06-01T10:00:00Z", "ok", "", 1, 0.1, 0.2, 1.0, false, false});
  ASSERT_TRUE(id);
  const storage::ResultRow row[] = {{7, 1, 1, 1, 1, 0, 0, 0.1, 0.1, 0.01}};
  ASSERT_TRUE(db.add_results(*id, row));  // outside a transaction: its own
  ASSERT_TRUE(db.begin());
  const storage::ResultRow more[] = {{8, 1, 1, 1, 1, 0, 0, 0.1, 0.1, 0.01}};
  ASSERT_TRUE(db.add_results(*id, more));
  db.rollback();
  EXPECT_EQ(*db.result_count(*id), 1) << "the rolled-back transaction took its savepoint with it";
  ASSERT_TRUE(db.begin());
  ASSERT_TRUE(db.add_results(*id, more));
  ASSERT_TRUE(db.commit());
  EXPECT_EQ(*db.result_count(*id), 2);
}
