// LinuxWatchdog without a watchdog device: a missing device is named; a regular file and a
// FIFO stand in for /dev/watchdog to check the byte protocol (a keep-alive byte per kick,
// the magic 'V' on an orderly stop, none when destroyed without stop); KickingClock kicks
// through long sleeps (on a simulated clock). Not tested here (no
// watchdog device on the host): WDIOC_SETTIMEOUT / WDIOC_GETTIMEOUT on a real device and the
// EINVAL of a timeout beyond its range; a file or FIFO answers ENOTTY, which the driver
// takes as "no ioctl interface, the requested timeout".
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "hal/clock/sim/sim_clock.hpp"
#include "hal/watchdog/kicking_clock.hpp"
#include "hal/watchdog/linux_watchdog.hpp"
#include "tests/support/read_text.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using hal::device::DeviceError;
using hal::watchdog::LinuxWatchdog;
using namespace std::chrono_literals;

TEST(LinuxWatchdog, MissingDeviceNamesThePath) {
  rgbdmon_test::TempDir tmp;
  LinuxWatchdog wd(tmp.file("watchdog"));
  auto st = wd.start(30s);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.code(), DeviceError::NotFound);
  EXPECT_NE(st.message().find("watchdog " + tmp.file("watchdog") + ": open"), std::string::npos) << st.message();
  auto k = wd.kick();
  ASSERT_FALSE(k);
  EXPECT_EQ(k.code(), DeviceError::Closed);
  EXPECT_NE(k.message().find(tmp.file("watchdog")), std::string::npos) << k.message();
}

TEST(LinuxWatchdog, TimeoutOutOfRangeIsRefused) {
  rgbdmon_test::TempDir tmp;
  std::ofstream(tmp.file("wd")).close();
  LinuxWatchdog wd(tmp.file("wd"));
  auto st = wd.start(0s);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.code(), DeviceError::BadConfig);
  EXPECT_NE(st.message().find("timeout 0 s"), std::string::npos) << st.message();
  EXPECT_EQ(rgbdmon_test::read_text(tmp.file("wd")), "");
}

TEST(LinuxWatchdog, RegularFileGetsKeepAlivesThenTheMagicClose) {
  rgbdmon_test::TempDir tmp;
  std::ofstream(tmp.file("wd")).close();
  LinuxWatchdog wd(tmp.file("wd"));
  ASSERT_TRUE(wd.start(15s));
  EXPECT_EQ(wd.timeout(), 15s);  // no ioctl interface: the requested one
  EXPECT_FALSE(wd.start(15s));   // already started
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(wd.kick());
  EXPECT_EQ(rgbdmon_test::read_text(tmp.file("wd")), "kkk");
  ASSERT_TRUE(wd.stop());
  EXPECT_EQ(rgbdmon_test::read_text(tmp.file("wd")), "kkkV");
  EXPECT_TRUE(wd.stop());        // stopping twice is harmless
  EXPECT_FALSE(wd.kick());       // closed
  EXPECT_EQ(rgbdmon_test::read_text(tmp.file("wd")), "kkkV");
}

TEST(LinuxWatchdog, DestroyedWithoutStopLeavesItArmed) {
  rgbdmon_test::TempDir tmp;
  std::ofstream(tmp.file("wd")).close();
  {
    LinuxWatchdog wd(tmp.file("wd"));
    ASSERT_TRUE(wd.start(60s));
    ASSERT_TRUE(wd.kick());
  }
  EXPECT_EQ(rgbdmon_test::read_text(tmp.file("wd")), "k");  // no 'V': a crashed appliance still resets the board
}

TEST(LinuxWatchdog, FifoReaderSeesTheByteProtocol) {
  rgbdmon_test::TempDir tmp;
  const std::string fifo = tmp.file("wd.fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);  // so that the driver's open does not block
  ASSERT_GE(reader, 0);
  LinuxWatchdog wd(fifo);
  ASSERT_TRUE(wd.start(10s));
  ASSERT_TRUE(wd.kick());
  ASSERT_TRUE(wd.kick());
  ASSERT_TRUE(wd.stop());
  char buf[16] = {};
  const ssize_t n = ::read(reader, buf, sizeof buf);
  ::close(reader);
  EXPECT_EQ(std::string(buf, n > 0 ? size_t(n) : 0), "kkV");
}

TEST(LinuxWatchdog, ReadOnlyDeviceIsAPermissionError) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: file modes do not stop the open";
  rgbdmon_test::TempDir tmp;
  std::ofstream(tmp.file("wd")).close();
  ::chmod(tmp.file("wd").c_str(), 0400);
  LinuxWatchdog wd(tmp.file("wd"));
  auto st = wd.start(10s);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.code(), DeviceError::Permission) << st.message();
}

TEST(KickingClock, LongSleepsAreCutIntoKickedSlices) {
  rgbdmon_test::TempDir tmp;
  std::ofstream(tmp.file("wd")).close();
  LinuxWatchdog wd(tmp.file("wd"));
  ASSERT_TRUE(wd.start(15s));
  hal::clock::sim::SimClock sim;
  hal::watchdog::KickingClock clock(sim);
  clock.sleep_for(10s);  // nothing attached: one plain sleep
  EXPECT_EQ(rgbdmon_test::read_text(tmp.file("wd")), "");
  clock.attach(wd, 3s);
  const auto t0 = clock.now();
  clock.sleep_for(10s);  // 3 + 3 + 3 + 1
  EXPECT_EQ(clock.now() - t0, 10s);
  EXPECT_EQ(rgbdmon_test::read_text(tmp.file("wd")), "kkkk");
  clock.sleep_for(0s);
  EXPECT_EQ(rgbdmon_test::read_text(tmp.file("wd")), "kkkk");
  EXPECT_EQ(clock.failed_kicks(), 0);
  ASSERT_TRUE(wd.stop());
  clock.sleep_for(4s);  // the watchdog is closed: both kicks fail, the sleep still happens
  EXPECT_EQ(clock.failed_kicks(), 2);
  EXPECT_EQ(clock.now() - t0, 14s);
  EXPECT_EQ(rgbdmon_test::read_text(tmp.file("wd")), "kkkkV");
}

}  // namespace
