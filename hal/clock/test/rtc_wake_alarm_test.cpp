// RtcWakeAlarm on files standing in for /sys/class/rtc/rtc0/wakealarm (no RTC on the host):
// clear-then-set with read-back, an empty alarm, errors naming the path; /dev/null plays an
// RTC that does not keep the alarm (it reads back empty). Not tested: a real RTC's EBUSY
// (avoided by the clear) and EINVAL.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "hal/clock/rtc_wake_alarm.hpp"
#include "tests/support/read_text.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using hal::clock::RtcWakeAlarm;
using hal::device::DeviceError;

TEST(RtcWakeAlarm, SetClearAndReadBack) {
  rgbdmon_test::TempDir tmp;
  const std::string path = tmp.file("wakealarm");
  std::ofstream(path).close();  // sysfs: empty = no alarm
  RtcWakeAlarm rtc(path);
  auto none = rtc.get();
  ASSERT_TRUE(none) << none.message();
  EXPECT_EQ(*none, 0);
  ASSERT_TRUE(rtc.set(1800000000));
  EXPECT_EQ(rgbdmon_test::read_text(path), "1800000000\n");
  auto at = rtc.get();
  ASSERT_TRUE(at);
  EXPECT_EQ(*at, 1800000000);
  ASSERT_TRUE(rtc.set(1800003600));  // over an alarm already set (clear first)
  EXPECT_EQ(*rtc.get(), 1800003600);
  ASSERT_TRUE(rtc.clear());
  EXPECT_EQ(rgbdmon_test::read_text(path), "0\n");
  EXPECT_EQ(*rtc.get(), 0);
}

TEST(RtcWakeAlarm, ErrorsNameThePath) {
  rgbdmon_test::TempDir tmp;
  const std::string missing = tmp.file("rtc9/wakealarm");
  RtcWakeAlarm rtc(missing);
  auto st = rtc.set(1800000000);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.code(), DeviceError::NotFound);
  EXPECT_NE(st.message().find("RTC wake alarm " + missing + ": open"), std::string::npos) << st.message();
  auto g = rtc.get();
  ASSERT_FALSE(g);
  EXPECT_NE(g.message().find(missing), std::string::npos) << g.message();

  const std::string bad = tmp.file("garbage");
  std::ofstream(bad) << "soon\n";
  auto r = RtcWakeAlarm(bad).get();
  ASSERT_FALSE(r);
  EXPECT_NE(r.message().find(bad + ": read \"soon\""), std::string::npos) << r.message();

  auto zero = RtcWakeAlarm(tmp.file("x")).set(0);
  ASSERT_FALSE(zero);
  EXPECT_EQ(zero.code(), DeviceError::BadConfig);
}

TEST(RtcWakeAlarm, AnAlarmThatDoesNotStickIsAnError) {
  RtcWakeAlarm rtc("/dev/null");  // takes every write, reads back nothing
  auto st = rtc.set(1800000000);
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("/dev/null: wrote 1800000000, read back 0"), std::string::npos) << st.message();
}

}  // namespace
