// The console without the epoch cycle (issue 15 item 4, the BeagleBone between wakes):
// device and cycle commands say that the cycle is not running and, when the RTC wake
// alarm tells, when the next wake is.
#include <gtest/gtest.h>

#include <sqlite3.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "firmware/console/config_editor.hpp"
#include "firmware/console/console_services.hpp"
#include "firmware/console/console_session.hpp"
#include "firmware/console/offline_control.hpp"
#include "firmware/storage/storage.hpp"
#include "firmware/uplink/outbox.hpp"
#include "tests/support/temp_dir.hpp"

using firmware::console::ControlError;
using firmware::console::OfflineControl;

TEST(ConsoleOffline, SaysWhenTheNextWakeIs) {
  std::string wake = "2026-06-01T14:00:00Z";
  OfflineControl c([&wake] { return wake; });
  const auto st = c.status();
  EXPECT_EQ(st.state, "between wakes (console only, no epoch cycle)");
  EXPECT_EQ(st.next_epoch_time, "2026-06-01T14:00:00Z");
  const auto lvdt = c.read_lvdt();
  ASSERT_FALSE(lvdt);
  EXPECT_EQ(lvdt.code(), ControlError::Unavailable);
  EXPECT_EQ(lvdt.message(),
            "the epoch cycle is between wakes; the next wake is at 2026-06-01T14:00:00Z (RTC wake alarm); while it "
            "runs, rgbdmon console --attach SOCKET reaches it");
  EXPECT_EQ(c.run_epoch().message(), lvdt.message());
  EXPECT_EQ(c.ping_instrument().message(), lvdt.message());
  EXPECT_EQ(c.check_station().message(), lvdt.message());
  EXPECT_EQ(c.self_test().at(0).detail,
            "not checked: the epoch cycle is not running in this console; next wake at 2026-06-01T14:00:00Z");
  wake.clear();  // no alarm set (or no RTC): as before
  EXPECT_EQ(c.status().state, "offline (console only, no epoch cycle)");
  EXPECT_EQ(c.read_lvdt().message(),
            "the epoch cycle is not running in this console; attach to the running appliance (rgbdmon console "
            "--attach SOCKET)");
  EXPECT_EQ(OfflineControl().status().next_epoch_time, "");
}

// `status` without the cycle says what this console knows: the kernel clock's sync state
// and the data directory's free space; the uplink is the cycle's.
TEST(ConsoleOffline, StatusSaysWhatItKnows) {
  OfflineControl c({}, std::filesystem::temp_directory_path());
  const auto st = c.status();
  EXPECT_TRUE(st.clock_sync.rfind("synchronized (max error ", 0) == 0 || st.clock_sync.rfind("unsynchronized", 0) == 0 ||
              st.clock_sync.rfind("unknown (adjtimex: ", 0) == 0)
      << st.clock_sync;
  EXPECT_EQ(st.uplink, "not running in this console");
  ASSERT_TRUE(st.disk_free_bytes && st.disk_total_bytes);
  EXPECT_LE(*st.disk_free_bytes, *st.disk_total_bytes);
  EXPECT_FALSE(st.outbox_depth);
  EXPECT_FALSE(st.cycle_uptime_s);
  EXPECT_EQ(st.watchdog, "");
  EXPECT_FALSE(OfflineControl().status().disk_free_bytes) << "no data directory given";
}

// Between wakes `status` reads the outbox the last wake left in the data directory's
// database (read-only: the cycle's next wake finds it as it was), as the running cycle
// says it: the records waiting and the last delivery; a database that a wake keeps locked
// is said to be busy.
TEST(ConsoleOffline, StatusReadsTheOutboxTheLastWakeLeft) {
  rgbdmon_test::TempDir tmp;
  const std::filesystem::path data = tmp.file("data");
  std::filesystem::create_directories(data);
  {
    firmware::storage::Storage db;
    ASSERT_TRUE(db.open(data / firmware::storage::Storage::kFileName));
    firmware::uplink::Outbox outbox;
    ASSERT_TRUE(outbox.open(db.handle(), db.file().string()));
    const std::uint8_t payload[] = {1, 2, 3};
    for (const char* id : {"a/1/summary", "a/1/points", "a/2/summary"})
      ASSERT_TRUE(outbox.enqueue(id, "rgbdmon/a/epoch", 0, payload, 1780000000000));
    ASSERT_TRUE(outbox.delivered(1780300000000));  // 2026-06-01T07:46:40Z
  }
  const auto db_file = data / firmware::storage::Storage::kFileName;

  OfflineControl offline({}, data);
  {  // Through a console session, as the technician reads it.
  firmware::console::ConfigEditor config;
  std::ofstream(tmp.file("rgbdmon.conf"))
      << "[appliance]\nid = bbb-test\nschedule_interval_s = 3600\ndata_dir = " << data.string()
      << "\n[capacities]\nimage_width = 648\nimage_height = 486\nscan_points = 60000\nfeatures = 5000\n"
         "[instrument]\nprotocol = sim\npath = auto\n[lvdt]\nprotocol = sim\npath = auto\n"
         "[gpio]\nchip = sim\ninstrument_power = P\nsensor_power = S\nstatus_led = L\nalarm_out = A\nwake_in = W\n"
         "[console]\nline_max = 200\n";
  auto loaded = config.load("", tmp.file("rgbdmon.conf"));
  ASSERT_TRUE(loaded) << loaded.message();
  firmware::storage::Storage console_db;
  ASSERT_TRUE(console_db.open(db_file));  // as rgbdmon console opens it
  const auto size_before = std::filesystem::file_size(db_file);
  core::console::PinGuard guard{{}, 3, 300000, [] { return std::int64_t(0); }};
  firmware::console::ConsoleServices services{config, console_db, nullptr, offline, guard, "no PIN (test)",
                                              [] { return std::string("2026-06-01T12:00:00Z"); }};
  firmware::console::ConsoleSession session(services);
  std::string out;
  session.start(out);
  out.clear();
  session.feed("status\r", out);
  EXPECT_NE(out.find("  outbox              3 records waiting\r\n"), std::string::npos) << out;
  EXPECT_NE(out.find("  last delivery       2026-06-01T07:46:40Z\r\n"), std::string::npos) << out;
  EXPECT_NE(out.find("  uplink              not running in this console\r\n"), std::string::npos) << out;
  EXPECT_EQ(std::filesystem::file_size(db_file), size_before) << "status wrote to the database";
  }  // the console's own connection closed: the wake below may take the database alone

  // A wake that holds the database exclusively: status says so, within its busy wait.
  sqlite3* writer = nullptr;
  ASSERT_EQ(sqlite3_open(db_file.c_str(), &writer), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(writer, "PRAGMA locking_mode=EXCLUSIVE; BEGIN EXCLUSIVE; DELETE FROM outbox WHERE id = 1;",
                         nullptr, nullptr, nullptr),
            SQLITE_OK)
      << sqlite3_errmsg(writer);
  const auto t0 = std::chrono::steady_clock::now();
  const auto busy = offline.status();
  const auto waited = std::chrono::steady_clock::now() - t0;
  EXPECT_FALSE(busy.outbox_depth);
  EXPECT_EQ(busy.last_delivery, "unknown: the database is busy (a wake writes it)");
  EXPECT_LT(waited, std::chrono::seconds(2));
  sqlite3_exec(writer, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(writer);
  EXPECT_EQ(offline.status().outbox_depth, 3);

  // A data directory without a database (a fresh card): nothing made there.
  const std::filesystem::path empty = tmp.file("empty");
  std::filesystem::create_directories(empty);
  const auto none = OfflineControl({}, empty).status();
  EXPECT_FALSE(none.outbox_depth);
  EXPECT_EQ(none.last_delivery, "no database yet");
  EXPECT_TRUE(std::filesystem::is_empty(empty));
}
