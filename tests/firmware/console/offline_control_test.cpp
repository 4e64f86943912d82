// The console without the epoch cycle (issue 15 item 4, the BeagleBone between wakes):
// device and cycle commands say that the cycle is not running and, when the RTC wake
// alarm tells, when the next wake is.
#include <gtest/gtest.h>

#include <filesystem>

#include "firmware/console/offline_control.hpp"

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
