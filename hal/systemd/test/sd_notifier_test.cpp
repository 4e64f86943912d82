// The sd_notify protocol against a real datagram socket standing in for systemd's
// NOTIFY_SOCKET (an abstract name and a path): READY=1, STATUS=, WATCHDOG=1, STOPPING=1;
// nothing without NOTIFY_SOCKET; WATCHDOG_PID of another process; errors that name the
// socket; the pair of watchdogs and the KickingClock feeding systemd's in long waits.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>

#include "hal/clock/sim/sim_clock.hpp"
#include "hal/systemd/sd_notifier.hpp"
#include "hal/watchdog/kicking_clock.hpp"
#include "hal/watchdog/linux_watchdog.hpp"
#include "hal/watchdog/watchdog_pair.hpp"
#include "tests/support/notify_listener.hpp"
#include "tests/support/read_text.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using hal::systemd::SdNotifier;
using rgbdmon_test::NotifyListener;
using Messages = std::vector<std::string>;
using namespace std::chrono_literals;

void notify_to(bool abstract_name) {
  NotifyListener systemd(abstract_name);
  ASSERT_TRUE(systemd.ok()) << systemd.name();
  SdNotifier n;
  ASSERT_TRUE(n.open(systemd.name(), 20000000));
  EXPECT_TRUE(n.enabled() && n.watchdog_enabled());
  EXPECT_EQ(n.timeout(), 20s);
  ASSERT_TRUE(n.ready());
  ASSERT_TRUE(n.status("image"));
  ASSERT_TRUE(n.status("two\nlines"));  // one STATUS line: a newline would start another key
  ASSERT_TRUE(n.kick());
  ASSERT_TRUE(n.stop());
  EXPECT_EQ(systemd.drain(1000),
            (Messages{"READY=1", "STATUS=image", "STATUS=two lines", "WATCHDOG=1", "STOPPING=1"}));
  EXPECT_EQ(n.sent(), 5);
  ASSERT_TRUE(n.status(std::string(1000, 'x')));  // cut to one datagram of 256 bytes
  const Messages long_one = systemd.drain(1000);
  ASSERT_EQ(long_one.size(), 1u);
  EXPECT_EQ(long_one[0], "STATUS=" + std::string(SdNotifier::kMaxMessage - 7, 'x'));
}

TEST(SdNotifier, AbstractSocketName) { notify_to(true); }
TEST(SdNotifier, SocketPath) { notify_to(false); }

TEST(SdNotifier, FromTheEnvironment) {
  NotifyListener systemd(true);
  ASSERT_TRUE(systemd.ok());
  ::setenv("NOTIFY_SOCKET", systemd.name().c_str(), 1);
  ::setenv("WATCHDOG_USEC", "3000000", 1);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  {
    SdNotifier n;
    ASSERT_TRUE(n.open_from_environment());
    EXPECT_EQ(n.timeout(), 3s);
    ASSERT_TRUE(n.kick());
    EXPECT_EQ(systemd.drain(1000), Messages{"WATCHDOG=1"});
  }
  ::setenv("WATCHDOG_PID", std::to_string(::getpid() + 1).c_str(), 1);  // another process's watchdog
  {
    SdNotifier n;
    ASSERT_TRUE(n.open_from_environment());
    EXPECT_TRUE(n.enabled());
    EXPECT_FALSE(n.watchdog_enabled());
    ASSERT_TRUE(n.kick());
    ASSERT_TRUE(n.ready());
    EXPECT_EQ(systemd.drain(1000), Messages{"READY=1"});
  }
  ::setenv("WATCHDOG_USEC", "soon", 1);
  {
    SdNotifier n;
    auto st = n.open_from_environment();
    ASSERT_FALSE(st);
    EXPECT_EQ(st.message(), "WATCHDOG_USEC='soon': not a number of microseconds");
  }
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
  SdNotifier off;  // not started by systemd: every call succeeds and sends nothing
  ASSERT_TRUE(off.open_from_environment());
  EXPECT_FALSE(off.enabled());
  EXPECT_TRUE(off.ready() && off.status("x") && off.kick() && off.stop());
  EXPECT_EQ(off.sent(), 0);
  EXPECT_EQ(off.timeout(), 0s);
}

TEST(SdNotifier, ErrorsNameTheSocket) {
  SdNotifier n;
  auto st = n.open("relative/notify", 0);
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("NOTIFY_SOCKET=relative/notify: not an absolute path"), std::string::npos) << st.message();
  // Nobody listens: the send fails with the socket's name (systemd gone, e.g. in a chroot).
  const std::string gone = "/tmp/rgbdmon-notify-nobody-" + std::to_string(::getpid()) + ".sock";
  ASSERT_TRUE(n.open(gone, 0));
  auto s = n.ready();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.message().rfind("NOTIFY_SOCKET=" + gone + ": ", 0), 0u) << s.message();
}

// systemd not reading: the queue fills, a send waits kSendTimeoutMs and then fails (the
// appliance goes on; its own watchdog still guards it). Nothing is lost before that.
TEST(SdNotifier, AFullQueueWaitsThenFails) {
  NotifyListener systemd(true);
  SdNotifier n;
  ASSERT_TRUE(n.open(systemd.name(), 20000000));
  int sent = 0;
  const auto t0 = std::chrono::steady_clock::now();
  core::Status<hal::device::DeviceError> st;
  while (sent < 100 && (st = n.kick())) ++sent;
  const auto waited = std::chrono::steady_clock::now() - t0;
  ASSERT_FALSE(st);
  EXPECT_GE(sent, 5);
  EXPECT_GE(waited, std::chrono::milliseconds(SdNotifier::kSendTimeoutMs - 100));
  EXPECT_LT(waited, std::chrono::milliseconds(3 * SdNotifier::kSendTimeoutMs));
  EXPECT_EQ(st.message().rfind("NOTIFY_SOCKET=" + systemd.name() + ": ", 0), 0u) << st.message();
  EXPECT_EQ(systemd.drain(1000).size(), size_t(sent));
  EXPECT_TRUE(n.kick());  // read: room again
}

TEST(WatchdogPair, KicksBothAndTheKickingClockFeedsSystemdInLongWaits) {
  rgbdmon_test::TempDir tmp;
  std::ofstream(tmp.file("wd")).close();
  hal::watchdog::LinuxWatchdog board(tmp.file("wd"));
  ASSERT_TRUE(board.start(60s));
  NotifyListener systemd(true);
  SdNotifier service;
  ASSERT_TRUE(service.open(systemd.name(), 20000000));  // WatchdogSec=20
  hal::watchdog::WatchdogPair pair(&board, &service);
  EXPECT_EQ(pair.timeout(), 20s);  // the shorter one
  ASSERT_TRUE(pair.kick());
  EXPECT_EQ(rgbdmon_test::read_text(tmp.file("wd")), "k");
  EXPECT_EQ(systemd.drain(1000), Messages{"WATCHDOG=1"});
  // The hour between two epochs: a kick every quarter of 20 s, i.e. more than twice per
  // WatchdogSec/2 as systemd asks.
  hal::clock::sim::SimClock sim;
  hal::watchdog::KickingClock clock(sim);
  clock.attach(pair, pair.timeout() / 4);
  // (systemd reads as they come; a UNIX datagram queue holds 10, so read every 40 s here)
  size_t kicks = 0;
  for (int i = 0; i < 90; ++i) {
    clock.sleep_for(40s);
    kicks += systemd.drain(1000).size();
  }
  EXPECT_EQ(kicks, 720u);
  EXPECT_EQ(rgbdmon_test::read_text(tmp.file("wd")).size(), 721u);
  EXPECT_EQ(clock.failed_kicks(), 0);
  hal::watchdog::WatchdogPair one(nullptr, &service);
  EXPECT_EQ(one.timeout(), 20s);
  EXPECT_TRUE(hal::watchdog::WatchdogPair().empty());
  EXPECT_EQ(hal::watchdog::WatchdogPair().timeout(), 0s);
  ASSERT_TRUE(board.stop());
}

}  // namespace
