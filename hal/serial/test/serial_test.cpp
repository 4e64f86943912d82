// The libserialport driver against a real pty, the GPIO driver's error path, the clocks.
#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "hal/clock/clock.hpp"
#include "hal/clock/sim/sim_clock.hpp"
#include "hal/gpio/gpiod_line.hpp"
#include "hal/serial/libserialport_port.hpp"
#include "hal/gpio/sim/sim_gpio.hpp"
#include "hal/serial/sim/sim_serial_device.hpp"
#include "tests/support/temp_dir.hpp"

using namespace std::chrono_literals;
using hal::device::DeviceError;

namespace {

// Echoes every byte back, upper-cased (so an echo is told apart from a loop-back).
class UpperEcho final : public hal::serial::sim::SimSerialDevice {
 public:
  using SimSerialDevice::SimSerialDevice;
  ~UpperEcho() override { stop(); }

 protected:
  void on_byte(uint8_t b) override {
    const uint8_t u = (b >= 'a' && b <= 'z') ? static_cast<uint8_t>(b - 32) : b;
    send(std::span<const uint8_t>(&u, 1));
  }
};

std::span<const uint8_t> bytes(std::string_view s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

// Reads until n bytes arrived or a read fails.
std::string read_n(hal::serial::SerialPort& port, size_t n) {
  std::string out;
  uint8_t buf[64];
  while (out.size() < n) {
    auto r = port.read(buf, 500ms);
    if (!r.ok()) break;
    out.append(reinterpret_cast<char*>(buf), *r);
  }
  return out;
}

}  // namespace

TEST(LibSerialPort, RoundTripOverPty) {
  rgbdmon_test::TempDir dir;
  ASSERT_TRUE(dir.ok());
  UpperEcho dev(dir.file("ttyECHO"));
  ASSERT_TRUE(dev.start().ok());
  hal::clock::SteadyClock clock;
  hal::serial::LibSerialPort port({.path = dev.path(), .baud = 115200}, clock);
  auto s = port.open();
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_TRUE(port.write_all(bytes("hello"), 200ms).ok());
  EXPECT_EQ(read_n(port, 5), "HELLO");
}

TEST(LibSerialPort, ReadTimeoutNamesTheDevice) {
  rgbdmon_test::TempDir dir;
  UpperEcho dev(dir.file("ttyQUIET"));
  ASSERT_TRUE(dev.start().ok());
  hal::clock::SteadyClock clock;
  hal::serial::LibSerialPort port({.path = dev.path()}, clock);
  ASSERT_TRUE(port.open().ok());
  uint8_t buf[8];
  const auto t0 = clock.now();
  auto r = port.read(buf, 100ms);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.code(), DeviceError::Timeout);
  EXPECT_NE(r.message().find(dev.path()), std::string::npos) << r.message();
  EXPECT_GE(clock.now() - t0, 90ms);
}

TEST(LibSerialPort, MissingDeviceIsNotFound) {
  hal::clock::SteadyClock clock;
  hal::serial::LibSerialPort port({.path = "/dev/rgbdmon-no-such-tty"}, clock);
  auto s = port.open();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), DeviceError::NotFound);
  EXPECT_NE(s.message().find("/dev/rgbdmon-no-such-tty"), std::string::npos) << s.message();
}

TEST(LibSerialPort, ReconnectsAfterTheDeviceVanishesAndReturns) {
  rgbdmon_test::TempDir dir;
  UpperEcho dev(dir.file("ttyUSB"));
  ASSERT_TRUE(dev.start().ok());
  hal::clock::SteadyClock clock;
  hal::serial::LibSerialPort port({.path = dev.path(), .reopen_backoff_min = 10ms, .reopen_backoff_max = 50ms}, clock);
  ASSERT_TRUE(port.open().ok());
  ASSERT_TRUE(port.write_all(bytes("a"), 200ms).ok());
  EXPECT_EQ(read_n(port, 1), "A");

  dev.power_off();
  uint8_t buf[8];
  auto r = port.read(buf, 100ms);
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(r.code() == DeviceError::Disconnected || r.code() == DeviceError::NotFound) << r.message();
  EXPECT_NE(r.message().find(dev.path()), std::string::npos) << r.message();
  // Still gone: the next call tries to reopen (backoff) and reports the missing path.
  auto w = port.write_all(bytes("b"), 60ms);
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.message().find(dev.path()), std::string::npos) << w.message();

  ASSERT_TRUE(dev.power_on().ok());
  auto w2 = port.write_all(bytes("c"), 500ms);
  ASSERT_TRUE(w2.ok()) << w2.message();
  EXPECT_EQ(read_n(port, 1), "C");
  EXPECT_EQ(port.reconnects(), 1);
}

TEST(LibSerialPort, ClosedPortIsAnError) {
  hal::clock::SteadyClock clock;
  hal::serial::LibSerialPort port({.path = "/dev/null-tty"}, clock);
  uint8_t buf[4];
  auto r = port.read(buf, 10ms);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.code(), DeviceError::Closed);
}

TEST(SimClock, AdvancesOnlyWhenSlept) {
  hal::clock::sim::SimClock c;
  const auto t0 = c.now();
  c.sleep_for(250ms);
  EXPECT_EQ(c.now() - t0, 250ms);
  c.advance(-5ms);  // ignored: monotonic
  EXPECT_EQ(c.now() - t0, 250ms);
}

TEST(LibSerialPort, BackoffRunsOnTheInjectedClock) {
  // With a simulated clock the reopen loop "sleeps" instantly: 1 s of attempts, no wall time.
  hal::clock::sim::SimClock clock;
  hal::serial::LibSerialPort port({.path = "/dev/rgbdmon-gone", .reopen_backoff_min = 10ms, .reopen_backoff_max = 80ms},
                                  clock);
  ASSERT_FALSE(port.open().ok());
  const auto t0 = clock.now();
  uint8_t buf[4];
  auto r = port.read(buf, 1000ms);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.code(), DeviceError::NotFound);
  EXPECT_NE(r.message().find("retrying with backoff"), std::string::npos) << r.message();
  EXPECT_GE(clock.now() - t0, 900ms);
}

TEST(GpiodLine, MissingChipNamesChipAndLine) {
  auto l = hal::gpio::GpiodLine::open({.chip = "rgbdmon-no-chip", .line = "INSTRUMENT_PWR"});
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.message().find("rgbdmon-no-chip"), std::string::npos) << l.message();
  EXPECT_NE(l.message().find("INSTRUMENT_PWR"), std::string::npos) << l.message();
  EXPECT_TRUE(l.code() == DeviceError::NotFound || l.code() == DeviceError::Permission) << l.message();
}

TEST(SimGpio, OutputsInputsAndUnknownLines) {
  hal::gpio::sim::SimGpioChip chip({"INSTR_PWR", "WAKE_IN"});
  auto pwr = chip.line("INSTR_PWR", hal::gpio::Direction::Output);
  ASSERT_TRUE(pwr.ok());
  ASSERT_TRUE(pwr->set(true).ok());
  EXPECT_TRUE(chip.level("INSTR_PWR"));
  auto wake = chip.line("WAKE_IN", hal::gpio::Direction::Input);
  ASSERT_TRUE(wake.ok());
  EXPECT_FALSE(*wake->get());
  chip.drive("WAKE_IN", true);
  EXPECT_TRUE(*wake->get());
  EXPECT_EQ(wake->set(false).code(), DeviceError::BadConfig);
  auto missing = chip.line("NOPE", hal::gpio::Direction::Output);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.code(), DeviceError::NotFound);
  EXPECT_NE(missing.message().find("\"NOPE\" not found on chip \"sim\""), std::string::npos) << missing.message();
}
