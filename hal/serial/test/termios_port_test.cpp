// TermiosSerialPort after its device went away: the instrument power-cycled onto a new pty
// behind the same link path, seen by flush_input() (the start of every exchange) both when
// the old pty has hung up and when it has not yet (its master still held open, as by the
// simulated device's thread in the middle of a poll), so the request goes to the new one.
#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <string>

#include "hal/clock/clock.hpp"
#include "hal/serial/termios_serial_port.hpp"
#include "hal/serial/sim/pty.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using namespace std::chrono_literals;
using hal::serial::sim::Pty;

// What arrived at a pty's master within 500 ms (empty when nothing did).
std::string received(const Pty& pty) {
  pollfd p{pty.master_fd(), POLLIN, 0};
  if (::poll(&p, 1, 500) <= 0) return {};
  char buf[64];
  const ssize_t n = ::read(pty.master_fd(), buf, sizeof buf);
  return n > 0 ? std::string(buf, size_t(n)) : std::string();
}

class TermiosPort : public ::testing::Test {
 protected:
  void SetUp() override {
    auto a = Pty::open();
    ASSERT_TRUE(a.ok()) << a.message();
    old_ = std::move(a.value());
    ASSERT_TRUE(old_.link(link_));
    ASSERT_TRUE(port_.open());
    auto b = Pty::open();  // the instrument back on a new pty
    ASSERT_TRUE(b.ok()) << b.message();
    new_ = std::move(b.value());
    ASSERT_TRUE(new_.link(link_));
  }
  // flush_input() reopened the port on the new pty: a request goes there.
  void expect_request_reaches_new_pty() {
    ASSERT_TRUE(port_.flush_input());
    EXPECT_EQ(port_.reconnects(), 1);
    const std::string ping = "%R1Q,5008:\r\n";
    ASSERT_TRUE(port_.write_all({reinterpret_cast<const uint8_t*>(ping.data()), ping.size()}, 500ms));
    EXPECT_EQ(received(new_), ping);
  }

  rgbdmon_test::TempDir tmp_;
  std::string link_ = tmp_.file("instrument");
  hal::clock::SteadyClock clock_;
  hal::serial::TermiosSerialPort port_{{link_, 115200}, clock_};
  Pty old_, new_;
};

TEST_F(TermiosPort, FlushReopensAfterAHangUp) {
  old_.close();  // the old device's hang-up shows at once
  expect_request_reaches_new_pty();
}

TEST_F(TermiosPort, FlushReopensWhenThePathNamesANewDeviceBeforeTheOldHangsUp) {
  expect_request_reaches_new_pty();  // the old master is still open: no POLLHUP yet
  EXPECT_EQ(received(old_), "");
}

}  // namespace
