// Times after 2038-01-19T03:14:07Z (the end of a 32-bit time_t) through the project's own
// paths: the epoch cycle's ISO 8601 times (epoch record, stored epoch, the console's next
// epoch), its millisecond clock, and the rgbdmon/1 summary's time.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/mapped_file.hpp"
#include "core/wire/record_codec.hpp"
#include "firmware/cycle/epoch_cycle.hpp"
#include "firmware/config/board_mapping.hpp"
#include "board/sim/sim_board.hpp"
#include "tests/firmware/cycle/sim_config.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace firmware;

constexpr std::int64_t kAfter2038 = 2240611200;  // 2041-01-01T00:00:00Z, > 2^31 - 1

// Formats with gmtime_r + strftime itself rather than core::iso_utc (the one helper the
// code uses): an independent check of the libc under the helper, so that a helper that
// went wrong on a 32-bit time_t could not agree with itself.
TEST(Time64, LibcFormatsAndParsesTimesAfter2038) {
  const std::time_t t = std::time_t(kAfter2038);
  std::tm tm{};
  ASSERT_NE(gmtime_r(&t, &tm), nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  EXPECT_STREQ(buf, "2041-01-01T00:00:00Z");
  EXPECT_EQ(std::int64_t(timegm(&tm)), kAfter2038);
  const auto tp = std::chrono::system_clock::from_time_t(t);
  EXPECT_EQ(std::int64_t(std::chrono::system_clock::to_time_t(tp)), kAfter2038);
}

TEST(Time64, WireSummaryKeepsATimeAfter2038) {
  core::wire::EpochSummary s;
  s.appliance_id = "bridge-07";
  s.epoch_id = "9001";
  s.time_s = kAfter2038;
  s.reference_epoch = "1";
  std::uint8_t buf[256];
  auto n = core::wire::encode_summary(s, buf);
  ASSERT_TRUE(n.ok()) << n.message();
  core::wire::EpochSummary d;
  ASSERT_TRUE(core::wire::decode_summary({buf, *n}, d).ok());
  EXPECT_EQ(d.time_s, kAfter2038);
}

// One epoch of the sim board's cycle with its wall-clock base in 2041.
TEST(Time64, EpochCycleStampsEpochsAfter2038) {
  rgbdmon_test::TempDir tmp;
  ASSERT_TRUE(tmp.ok());
  const fs::path data = tmp.file("data");
  fs::create_directories(data);
  const firmware::config::Config cfg = rgbdmon_test::small_sim_config("y2038");
  storage::Storage db;
  storage::RawRing ring;
  ASSERT_TRUE(db.open(data / "rgbdmon.db"));
  ASSERT_TRUE(ring.open(data / "raw", 64u << 20, 32));
  board::sim::SimBoard board(firmware::config::board_settings(cfg), data, rgbdmon_test::quick_board_options());
  auto bs = board.start();
  ASSERT_TRUE(bs) << bs.message();
  cycle::EpochCycle cyc(cfg, board.devices(), db, ring, data, rgbdmon_test::quick_cycle_settings());
  const auto clock_zero = std::chrono::duration_cast<std::chrono::seconds>(board.schedule_clock().now().time_since_epoch());
  cyc.set_time_base(kAfter2038 - clock_zero.count());
  auto cs = cyc.start();
  ASSERT_TRUE(cs) << cs.message();

  const auto& e = cyc.run_epoch_now();
  EXPECT_EQ(e.record.status, "ok") << e.record.reason;
  EXPECT_EQ(e.record.time.substr(0, 14), "2041-01-01T00:") << e.record.time;
  std::vector<storage::EpochRecord> stored;
  stored.reserve(1);
  ASSERT_TRUE(db.recent_epochs(1, stored));
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_EQ(stored[0].time, e.record.time);
  EXPECT_GE(cyc.now_ms(), kAfter2038 * 1000);
  EXPECT_EQ(cyc.status().next_epoch_time.substr(0, 14), "2041-01-01T01:") << cyc.status().next_epoch_time;
}

// A file whose times are in 2041 (set with utimensat, the project's 64-bit time_t).
class FileStampedAfter2038 : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(tmp_.ok());
    path_ = tmp_.file("epoch.json");
    { std::ofstream(path_) << kText; }
    const timespec times[2] = {{time_t(kAfter2038), 0}, {time_t(kAfter2038), 0}};
    ASSERT_EQ(::utimensat(AT_FDCWD, path_.c_str(), times, 0), 0) << path_ << ": " << std::strerror(errno);
  }
  static constexpr std::string_view kText = "{\"format\": \"rgbd-epoch/1\"}\n";
  rgbdmon_test::TempDir tmp_;
  std::string path_;
};

TEST_F(FileStampedAfter2038, IsStatedAndMappedByTheProjectsOwnCalls) {
  struct stat st {};
  ASSERT_EQ(::stat(path_.c_str(), &st), 0) << path_ << ": " << std::strerror(errno);
  EXPECT_EQ(std::int64_t(st.st_mtime), kAfter2038);
  core::io::MappedFile m;
  auto ms = m.open(path_);
  ASSERT_TRUE(ms) << ms.message();
  EXPECT_EQ(m.text(), kText);
}

// std::filesystem's stat is inside the C++ runtime library, built with its own time_t:
// Debian 12's armhf libstdc++ has a 32-bit one (its stat64 fails with EOVERFLOW on such a
// file), which no flag of this build changes. Skipped there with the reason (docs/arm.md).
TEST_F(FileStampedAfter2038, IsStatedByStdFilesystem) {
  std::error_code ec;
  const bool regular = fs::is_regular_file(path_, ec);
  if (ec.value() == EOVERFLOW)
    GTEST_SKIP() << "this C++ runtime's std::filesystem has a 32-bit time_t (" << path_ << ": "
                 << ec.message() << "): files written after 2038-01-19 need a 64-bit-time userland";
  EXPECT_TRUE(regular) << ec.message();
  EXPECT_EQ(fs::file_size(path_, ec), kText.size()) << ec.message();
  const auto written = fs::last_write_time(path_, ec);
  ASSERT_FALSE(ec) << ec.message();
  const auto since_1970 = std::chrono::file_clock::to_sys(written).time_since_epoch();
  EXPECT_EQ(std::chrono::duration_cast<std::chrono::seconds>(since_1970).count(), kAfter2038);
}

}  // namespace
