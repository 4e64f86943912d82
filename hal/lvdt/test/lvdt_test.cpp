// ModbusLvdt and AsciiLvdt through the real libserialport driver against the simulated
// conditioners on ptys, and ModbusLvdt against pymodbus as an independent Modbus peer.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "hal/clock/clock.hpp"
#include "hal/lvdt/ascii_lvdt.hpp"
#include "hal/lvdt/modbus_lvdt.hpp"
#include "hal/serial/libserialport_port.hpp"
#include "hal/lvdt/sim/sim_lvdt.hpp"
#include "tests/support/temp_dir.hpp"
#include "hal/lvdt/test/pymodbus_peer.hpp"

using namespace std::chrono_literals;
using hal::lvdt::LvdtStatus;
using hal::lvdt::WordOrder;
using hal::lvdt::SensorError;

namespace {

struct Rig {
  rgbdmon_test::TempDir dir;
  hal::clock::SteadyClock clock;
  std::unique_ptr<hal::serial::LibSerialPort> port;

  void open(const std::string& path) {
    port = std::make_unique<hal::serial::LibSerialPort>(hal::serial::SerialConfig{.path = path, .baud = 9600}, clock);
    auto s = port->open();
    ASSERT_TRUE(s.ok()) << s.message();
  }
};

hal::lvdt::ModbusLvdtConfig modbus_config(WordOrder order, uint16_t address, uint8_t function) {
  return {.slave = 7, .function = function, .address = address, .order = order, .timeout = 150ms, .retries = 1};
}

}  // namespace

class ModbusLvdtTest : public ::testing::TestWithParam<WordOrder> {};

TEST_P(ModbusLvdtTest, FloatReadInBothWordOrders) {
  Rig rig;
  const WordOrder order = GetParam();
  hal::lvdt::sim::SimModbusLvdt dev(rig.dir.file("ttyLVDT"), {.slave = 7, .address = 0x10, .order = order});
  ASSERT_TRUE(dev.start().ok());
  dev.state().set(3.8412);
  rig.open(dev.path());
  hal::lvdt::ModbusLvdt lvdt(*rig.port, rig.clock, modbus_config(order, 0x10, hal::lvdt::kModbusReadInput));
  auto r = lvdt.read();
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_NEAR(r->mm, 3.8412, 1e-6);
  dev.state().set(-12.5);
  auto r2 = lvdt.read();
  ASSERT_TRUE(r2.ok()) << r2.message();
  EXPECT_DOUBLE_EQ(r2->mm, -12.5);

  // The other word order reads a different number: the setting matters.
  const WordOrder other = order == WordOrder::HighFirst ? WordOrder::LowFirst : WordOrder::HighFirst;
  hal::lvdt::ModbusLvdt wrong(*rig.port, rig.clock, modbus_config(other, 0x10, hal::lvdt::kModbusReadInput));
  auto r3 = wrong.read();
  EXPECT_TRUE(!r3.ok() || std::abs(r3->mm + 12.5) > 1.0);
}

INSTANTIATE_TEST_SUITE_P(WordOrders, ModbusLvdtTest, ::testing::Values(WordOrder::HighFirst, WordOrder::LowFirst));

TEST(ModbusLvdt, ExceptionNoProbeOverRangeAndSilence) {
  Rig rig;
  hal::lvdt::sim::SimModbusLvdt dev(rig.dir.file("ttyLVDT"), {.slave = 7});
  ASSERT_TRUE(dev.start().ok());
  rig.open(dev.path());
  auto cfg = modbus_config(WordOrder::HighFirst, 0, hal::lvdt::kModbusReadHolding);
  cfg.scale = 0.5;
  hal::lvdt::ModbusLvdt lvdt(*rig.port, rig.clock, cfg);

  dev.state().set(4.0);
  auto ok = lvdt.read();
  ASSERT_TRUE(ok.ok()) << ok.message();
  EXPECT_DOUBLE_EQ(ok->mm, 2.0);  // scale

  dev.set_exception(0x04);
  auto ex = lvdt.read();
  ASSERT_FALSE(ex.ok());
  EXPECT_EQ(ex.code(), SensorError::DeviceException);
  EXPECT_NE(ex.message().find("exception 4"), std::string::npos) << ex.message();
  EXPECT_NE(ex.message().find(dev.path()), std::string::npos) << ex.message();

  dev.state().set(0, LvdtStatus::NoProbe);
  auto np = lvdt.read();
  ASSERT_FALSE(np.ok());
  EXPECT_EQ(np.code(), SensorError::NoProbe);

  dev.state().set(0, LvdtStatus::OverRange);
  auto orange = lvdt.read();
  ASSERT_FALSE(orange.ok());
  EXPECT_EQ(orange.code(), SensorError::OverRange);

  dev.state().set(900.0);  // beyond the configured stroke: over range, not a number
  cfg.range_mm = 25.0;
  hal::lvdt::ModbusLvdt ranged(*rig.port, rig.clock, cfg);
  auto big = ranged.read();
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.code(), SensorError::OverRange);

  dev.state().set_silent(true);
  auto quiet = lvdt.read();
  ASSERT_FALSE(quiet.ok());
  EXPECT_EQ(quiet.code(), SensorError::Timeout);
  EXPECT_NE(quiet.message().find(dev.path()), std::string::npos) << quiet.message();
}

TEST(ModbusLvdt, IllegalAddressIsAnException) {
  Rig rig;
  hal::lvdt::sim::SimModbusLvdt dev(rig.dir.file("ttyLVDT"), {.slave = 7, .address = 0});
  ASSERT_TRUE(dev.start().ok());
  rig.open(dev.path());
  hal::lvdt::ModbusLvdt lvdt(*rig.port, rig.clock, modbus_config(WordOrder::HighFirst, 100, 3));
  auto r = lvdt.read();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.code(), SensorError::DeviceException);
  EXPECT_NE(r.message().find("exception 2"), std::string::npos) << r.message();
}

// Line faults (docs/robustness.md, "Device faults"): each read fails with a named error and
// the next read, with the fault gone, is a clean number again.
TEST(ModbusLvdt, LineFaultsAreNamedErrorsAndTheNextReadIsClean) {
  Rig rig;
  hal::lvdt::sim::SimModbusLvdt dev(rig.dir.file("ttyLVDT"), {.slave = 7});
  ASSERT_TRUE(dev.start().ok());
  rig.open(dev.path());
  hal::lvdt::ModbusLvdt lvdt(*rig.port, rig.clock, modbus_config(WordOrder::HighFirst, 0, 3));
  dev.state().set(1.25);
  using hal::lvdt::sim::ModbusFault;
  const struct {
    ModbusFault fault;
    SensorError code;
    const char* says;
  } cases[] = {
      {ModbusFault::Corrupted, SensorError::Protocol, "CRC"},
      {ModbusFault::WrongSlave, SensorError::Protocol, "from slave 8, expected slave 7"},
      {ModbusFault::WrongFunction, SensorError::Protocol, "function 0x04, expected 0x03"},
  };
  for (const auto& c : cases) {
    dev.set_fault(c.fault, 1);
    auto bad = lvdt.read();
    ASSERT_FALSE(bad.ok()) << c.says;
    EXPECT_EQ(bad.code(), c.code) << bad.message();
    EXPECT_NE(bad.message().find(c.says), std::string::npos) << bad.message();
    EXPECT_NE(bad.message().find(dev.path()), std::string::npos) << bad.message();
    auto good = lvdt.read();
    ASSERT_TRUE(good.ok()) << c.says << ": " << good.message();
    EXPECT_DOUBLE_EQ(good->mm, 1.25);
  }

  // Late beyond both attempts (2 x 150 ms): a timeout; the late frames are flushed before
  // the next request, which reads the current value.
  dev.set_fault(ModbusFault::Late, 1, 400ms);
  auto late = lvdt.read();
  ASSERT_FALSE(late.ok());
  EXPECT_EQ(late.code(), SensorError::Timeout) << late.message();
  std::this_thread::sleep_for(300ms);
  dev.state().set(2.5);
  auto after = lvdt.read();
  ASSERT_TRUE(after.ok()) << after.message();
  EXPECT_DOUBLE_EQ(after->mm, 2.5);

  // Unplugged: a disconnection naming the device; plugged in again: read as before.
  dev.power_off();
  auto gone = lvdt.read();
  ASSERT_FALSE(gone.ok());
  EXPECT_TRUE(gone.code() == SensorError::Disconnected || gone.code() == SensorError::Timeout) << gone.message();
  EXPECT_NE(gone.message().find(dev.path()), std::string::npos) << gone.message();
  ASSERT_TRUE(dev.power_on().ok());
  auto back = lvdt.read();
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_DOUBLE_EQ(back->mm, 2.5);
}

TEST(AsciiLvdt, ReadingsAndStates) {
  Rig rig;
  hal::lvdt::sim::SimAsciiLvdt dev(rig.dir.file("ttyASCII"), {.channel = 2});
  ASSERT_TRUE(dev.start().ok());
  rig.open(dev.path());
  hal::lvdt::AsciiLvdt lvdt(*rig.port, rig.clock, {.timeout = 150ms, .retries = 1});
  dev.state().set(-3.8412);
  auto r = lvdt.read();
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_DOUBLE_EQ(r->mm, -3.8412);
  dev.state().set(0, LvdtStatus::NoProbe);
  EXPECT_EQ(lvdt.read().code(), SensorError::NoProbe);
  dev.state().set(0, LvdtStatus::OverRange);
  EXPECT_EQ(lvdt.read().code(), SensorError::OverRange);
  dev.state().set_silent(true);
  auto q = lvdt.read();
  ASSERT_FALSE(q.ok());
  EXPECT_EQ(q.code(), SensorError::Timeout);
  EXPECT_NE(q.message().find(dev.path()), std::string::npos) << q.message();
}

TEST(ModbusLvdt, AgainstPymodbus) {
  if (!rgbdmon_test::PymodbusPeer::available()) GTEST_SKIP() << rgbdmon_test::PymodbusPeer::skip_reason();
  Rig rig;
  const std::string link = rig.dir.file("ttyPYMODBUS");
  rgbdmon_test::PymodbusPeer peer(link, "7", "3.8412");
  ASSERT_TRUE(peer.started()) << "pymodbus peer did not start";
  rig.open(link);
  auto cfg = modbus_config(WordOrder::HighFirst, 0, hal::lvdt::kModbusReadHolding);
  cfg.timeout = 500ms;
  cfg.retries = 3;
  hal::lvdt::ModbusLvdt lvdt(*rig.port, rig.clock, cfg);
  auto r = lvdt.read();
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_NEAR(r->mm, 3.8412, 1e-6);
  cfg.slave = 9;  // pymodbus does not answer other slaves
  cfg.retries = 0;
  cfg.timeout = 200ms;
  hal::lvdt::ModbusLvdt other(*rig.port, rig.clock, cfg);
  EXPECT_EQ(other.read().code(), SensorError::Timeout);
}
