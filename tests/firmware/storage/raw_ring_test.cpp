#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <string>
#include <vector>

#include "firmware/storage/atomic_file.hpp"
#include "firmware/storage/raw_ring.hpp"
#include "temp_dir.hpp"

using namespace firmware::storage;
namespace fs = std::filesystem;

TEST(AtomicFile, WritesCompletelyAndLeavesNoTemporary) {
  TempDir dir("atomic");
  const fs::path f = dir.path / "pin";
  ASSERT_TRUE(write_file_atomic(f.c_str(), "first", 0600));
  ASSERT_TRUE(write_file_atomic(f.c_str(), "second version", 0600));
  std::ifstream in(f);
  std::string s;
  std::getline(in, s);
  EXPECT_EQ(s, "second version");
  struct stat st{};
  ASSERT_EQ(::stat(f.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) n += !is_temp_name(e.path().filename().string());
  EXPECT_EQ(n, 1u);
  EXPECT_FALSE(fs::exists(dir.path / ".pin.tmp"));
  EXPECT_TRUE(is_temp_name(".image.jpg.tmp"));
  EXPECT_FALSE(is_temp_name("image.jpg"));
  auto bad = write_file_atomic((dir.path / "missing-dir" / "x").c_str(), "y");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.code(), StorageError::Io);
  EXPECT_NE(bad.message().find("missing-dir/.x.tmp"), std::string::npos) << bad.message();
}

TEST(RawRing, QuotaEvictsOldestButNeverTheReference) {
  TempDir dir("ring-quota");
  RawRing ring;
  ASSERT_TRUE(ring.open(dir.path / "raw", 10000, 64));
  const std::string image(3000, 'i');
  ring.protect(1);
  for (int e = 1; e <= 6; ++e) {
    ASSERT_TRUE(ring.store(e, "image.jpg", image)) << e;
    EXPECT_LE(ring.used_bytes(), ring.quota_bytes());
  }
  EXPECT_TRUE(ring.has(1));  // the reference, although the oldest
  EXPECT_FALSE(ring.has(2));
  EXPECT_FALSE(ring.has(3));
  EXPECT_FALSE(ring.has(4));
  EXPECT_TRUE(ring.has(5));
  EXPECT_TRUE(ring.has(6));
  EXPECT_EQ(ring.used_bytes(), 9000u);
  EXPECT_FALSE(fs::exists(ring.epoch_dir(2)));
  // Replacing a file counts only its new size.
  ASSERT_TRUE(ring.store(6, "image.jpg", std::string(1000, 'j')));
  EXPECT_EQ(ring.used_bytes(), 7000u);
  // Too big for the quota at all.
  auto huge = ring.store(7, "scan.ply", std::string(20000, 's'));
  ASSERT_FALSE(huge);
  EXPECT_EQ(huge.code(), StorageError::Quota);
  EXPECT_NE(huge.message().find("scan.ply of epoch 7 (20000 bytes) is larger than the quota"), std::string::npos);
  // Bad names are refused (no path tricks).
  EXPECT_EQ(ring.store(7, "../x", "y").code(), StorageError::Refused);
  EXPECT_EQ(ring.store(7, ".hidden", "y").code(), StorageError::Refused);
  // The same state is found again after a restart.
  RawRing again;
  ASSERT_TRUE(again.open(dir.path / "raw", 10000, 64));
  EXPECT_EQ(again.used_bytes(), 7000u);
  EXPECT_EQ(again.epoch_count(), 3u);
}

TEST(RawRing, OnlyReferenceAndCurrentLeftIsAQuotaError) {
  TempDir dir("ring-full");
  RawRing ring;
  ASSERT_TRUE(ring.open(dir.path, 5000, 8));
  ring.protect(1);
  ASSERT_TRUE(ring.store(1, "image.jpg", std::string(3000, 'a')));
  ASSERT_TRUE(ring.store(2, "image.jpg", std::string(1500, 'b')));
  auto st = ring.store(2, "scan.ply", std::string(1000, 'c'));
  ASSERT_FALSE(st);
  EXPECT_EQ(st.code(), StorageError::Quota);
  EXPECT_NE(st.message().find("only the reference and the current epoch are left"), std::string::npos);
  EXPECT_TRUE(ring.has(1));
}

TEST(RawRing, CapacityOfEpochsEvictsTheOldest) {
  TempDir dir("ring-capacity");
  RawRing ring;
  ASSERT_TRUE(ring.open(dir.path, 1 << 20, 3));
  for (int e = 1; e <= 5; ++e) ASSERT_TRUE(ring.store(e, "a.bin", "x")) << e;
  EXPECT_EQ(ring.epoch_count(), 3u);
  EXPECT_FALSE(ring.has(2));
  EXPECT_TRUE(ring.has(3));
}

TEST(RawRing, TemporaryFromACrashIsNotCompleteAndIsCleanedAtStart) {
  TempDir dir("ring-crash");
  const fs::path raw = dir.path / "raw";
  RawRing running;
  ASSERT_TRUE(running.open(raw, 1 << 20, 16));
  ASSERT_TRUE(running.store(4, "scan.ply", "ply complete"));
  // A power cut while writing: the temporaries are there, the rename never happened.
  std::ofstream(raw / "000000000004" / ".image.jpg.tmp") << "half an ima";
  fs::create_directories(raw / "000000000005");
  std::ofstream(raw / "000000000005" / ".scan.ply.tmp") << "half";
  std::vector<std::string> files;
  ASSERT_TRUE(running.files(4, files));
  EXPECT_EQ(files, std::vector<std::string>{"scan.ply"});  // never listed as complete
  ASSERT_TRUE(running.files(5, files));
  EXPECT_TRUE(files.empty());
  // The next start removes them.
  RawRing ring;
  ASSERT_TRUE(ring.open(raw, 1 << 20, 16));
  EXPECT_EQ(ring.temporaries_removed(), 2u);
  EXPECT_FALSE(fs::exists(raw / "000000000004" / ".image.jpg.tmp"));
  EXPECT_FALSE(fs::exists(raw / "000000000005"));  // it held nothing complete
  ASSERT_TRUE(ring.files(4, files));
  EXPECT_EQ(files, std::vector<std::string>{"scan.ply"});
  EXPECT_EQ(ring.used_bytes(), 12u);
  EXPECT_EQ(ring.epoch_count(), 1u);
  EXPECT_FALSE(ring.has(5));
}

// Eviction renames the epoch's directory to a temporary first: a power cut halfway through
// removing its files (found by the power-loss trials: epoch.json gone, the scan still there)
// leaves a temporary that the next start removes, not a partial epoch taken as complete.
TEST(RawRing, EvictionCutShortLeavesNoPartialEpoch) {
  TempDir dir("ring-evict");
  const fs::path raw = dir.path / "raw";
  {
    RawRing ring;
    ASSERT_TRUE(ring.open(raw, 1 << 20, 16));
    ASSERT_TRUE(ring.store(7, "epoch.json", "{}"));
    ASSERT_TRUE(ring.store(7, "scan.ply", "ply"));
    ASSERT_TRUE(ring.store(8, "scan.ply", "ply"));
    ASSERT_TRUE(ring.remove(7));
    EXPECT_FALSE(ring.has(7));
    EXPECT_FALSE(fs::exists(raw / "000000000007"));
    EXPECT_FALSE(fs::exists(raw / ".000000000007.evict.tmp"));
  }
  // What a cut after the rename leaves: the renamed directory with some files left.
  fs::create_directories(raw / ".000000000006.evict.tmp");
  std::ofstream(raw / ".000000000006.evict.tmp" / "scan.ply") << "ply";
  RawRing ring;
  ASSERT_TRUE(ring.open(raw, 1 << 20, 16));
  EXPECT_FALSE(fs::exists(raw / ".000000000006.evict.tmp"));
  EXPECT_FALSE(ring.has(6));
  EXPECT_EQ(ring.epoch_count(), 1u);
  EXPECT_TRUE(ring.has(8));
}

TEST(RawRing, StoreFileCopiesAtomically) {
  TempDir dir("ring-copy");
  const fs::path src = dir.path / "image.jpg";
  std::ofstream(src) << std::string(2500, 'p');
  RawRing ring;
  ASSERT_TRUE(ring.open(dir.path / "raw", 1 << 20, 8));
  ASSERT_TRUE(ring.store_file(3, "image.jpg", src));
  EXPECT_EQ(fs::file_size(ring.epoch_dir(3) / "image.jpg"), 2500u);
  EXPECT_EQ(ring.used_bytes(), 2500u);
  auto missing = ring.store_file(3, "scan.ply", dir.path / "nope.ply");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.code(), StorageError::Io);
  EXPECT_NE(missing.message().find("nope.ply"), std::string::npos);
}
