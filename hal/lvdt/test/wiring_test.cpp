// LVDTs as wired in the field: every framing (8N1, 8E1, 8O1, 8N2) through both serial
// drivers against the simulated conditioner and against pymodbus; eight channels of every
// data type on two slaves read with 0x03 and 0x04; one channel's exception or silence is
// that channel's named error while the others read on.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hal/clock/clock.hpp"
#include "hal/lvdt/modbus_lvdt.hpp"
#include "hal/lvdt/sim/sim_lvdt.hpp"
#include "hal/serial/libserialport_port.hpp"
#include "hal/serial/serial_framing.hpp"
#include "hal/serial/termios_serial_port.hpp"
#include "tests/support/temp_dir.hpp"
#include "hal/lvdt/test/pymodbus_peer.hpp"

using namespace std::chrono_literals;
using hal::lvdt::DataType;
using hal::lvdt::ModbusLvdt;
using hal::lvdt::ModbusLvdtConfig;
using hal::lvdt::SensorError;
using hal::lvdt::WordOrder;

namespace {

enum class Driver { LibSerialPort, Termios };

struct Line {
  rgbdmon_test::TempDir dir;
  hal::clock::SteadyClock clock;
  std::unique_ptr<hal::serial::SerialPort> port;

  void open(const std::string& path, const char* framing, Driver driver = Driver::LibSerialPort) {
    hal::serial::SerialConfig c{.path = path, .baud = 9600};
    ASSERT_TRUE(hal::serial::set_framing(framing, c)) << framing;
    if (driver == Driver::LibSerialPort) port = std::make_unique<hal::serial::LibSerialPort>(c, clock);
    else port = std::make_unique<hal::serial::TermiosSerialPort>(c, clock);
    auto s = port->open();
    ASSERT_TRUE(s.ok()) << s.message();
  }
};

hal::lvdt::sim::SimLineFraming sim_framing(const char* name) {
  hal::serial::SerialConfig c;
  EXPECT_TRUE(hal::serial::set_framing(name, c)) << name;
  return {c.parity, c.stop_bits};
}

}  // namespace

TEST(SerialFraming, NamesAndSettings) {
  hal::serial::SerialConfig c;
  for (const char* n : {"8N1", "8E1", "8O1", "8N2"}) {
    ASSERT_TRUE(hal::serial::set_framing(n, c)) << n;
    EXPECT_EQ(hal::serial::framing_name(c), n);
  }
  ASSERT_TRUE(hal::serial::set_framing("8E1", c));
  EXPECT_EQ(c.parity, hal::serial::Parity::Even);
  EXPECT_EQ(c.stop_bits, 1);
  for (const char* bad : {"8E2", "7E1", "8X1", "8N3", "", "8N1 "}) {
    EXPECT_FALSE(hal::serial::set_framing(bad, c)) << bad;
    EXPECT_EQ(hal::serial::framing_name(c), "8E1") << bad;  // unchanged
  }
}

class Framing : public ::testing::TestWithParam<std::tuple<const char*, Driver>> {};

// The driver sets the framing on the line; the simulated conditioner answers only when
// the line shows its own framing (as far as a pty shows it: hal/lvdt/sim/sim_lvdt.hpp).
TEST_P(Framing, ReadsWhenBothSidesAgreeAndNotOtherwise) {
  const auto [name, driver] = GetParam();
  Line line;
  hal::lvdt::sim::SimModbusLvdt dev(line.dir.file("ttyLVDT"), hal::lvdt::sim::SimLvdtConfig{.slave = 3}, sim_framing(name));
  ASSERT_TRUE(dev.start().ok());
  dev.state().set(-7.125);
  line.open(dev.path(), name, driver);
  ModbusLvdt lvdt(*line.port, line.clock, {.slave = 3, .timeout = 150ms, .retries = 0});
  auto r = lvdt.read();
  ASSERT_TRUE(r.ok()) << name << ": " << r.message();
  EXPECT_DOUBLE_EQ(r->mm, -7.125);
  EXPECT_EQ(dev.framing_errors(), 0);

  // A driver on a framing the pty tells apart (odd parity or two stop bits) is not answered.
  const char* other = std::string_view(name) == "8O1" || std::string_view(name) == "8N2" ? "8N1" : "8O1";
  Line wrong;
  wrong.open(dev.path(), other, driver);
  ModbusLvdt miswired(*wrong.port, wrong.clock, {.slave = 3, .timeout = 100ms, .retries = 0});
  auto w = miswired.read();
  ASSERT_FALSE(w.ok()) << name << " read with " << other;
  EXPECT_EQ(w.code(), SensorError::Timeout) << w.message();
  EXPECT_GE(dev.framing_errors(), 1);
}

INSTANTIATE_TEST_SUITE_P(AllFramings, Framing,
                         ::testing::Combine(::testing::Values("8N1", "8E1", "8O1", "8N2"),
                                            ::testing::Values(Driver::LibSerialPort, Driver::Termios)));

// Eight channels on one bus: two slaves, every data type and word order, scale and
// offset, read alternately with 0x03 and 0x04; a value comes back within half a unit of
// its data type (the conditioner's quantisation).
TEST(LvdtChannels, EightChannelsEveryTypeBothFunctions) {
  struct Channel {
    hal::lvdt::sim::SimLvdtConfig sim;
    double mm;
  };
  const Channel channels[] = {
      {{.slave = 1, .address = 0, .type = DataType::Float32}, 3.8412},
      {{.slave = 1, .address = 3, .order = WordOrder::LowFirst, .type = DataType::Float32, .status_register = false}, -0.5},
      {{.slave = 1, .address = 5, .type = DataType::Int16, .scale = 0.001}, -12.345},
      {{.slave = 1, .address = 7, .type = DataType::Uint16, .scale = 0.01, .offset = -100, .status_register = false}, 4.56},
      {{.slave = 2, .address = 0, .type = DataType::Int32, .scale = 0.0001, .status_register = false}, 123.4567},
      {{.slave = 2, .address = 2, .order = WordOrder::LowFirst, .type = DataType::Int32, .scale = 0.0001}, -98.7654},
      {{.slave = 2, .address = 10, .type = DataType::Int16, .scale = 0.01, .offset = 5}, 7.77},
      {{.slave = 2, .address = 20, .type = DataType::Float32, .scale = 2.0}, 50.25},
  };
  static_assert(std::size(channels) == hal::lvdt::kMaxChannels);
  std::array<hal::lvdt::sim::SimLvdtConfig, hal::lvdt::kMaxChannels> sims{};
  for (size_t i = 0; i < sims.size(); ++i) sims[i] = channels[i].sim;
  Line line;
  hal::lvdt::sim::SimModbusLvdt dev(line.dir.file("ttyBUS"), sims, sim_framing("8E1"));
  ASSERT_TRUE(dev.start().ok());
  for (size_t i = 0; i < sims.size(); ++i) dev.state(i).set(channels[i].mm);
  line.open(dev.path(), "8E1");

  std::vector<std::unique_ptr<ModbusLvdt>> drivers;
  for (size_t i = 0; i < sims.size(); ++i) {
    const auto& s = channels[i].sim;
    ModbusLvdtConfig c{.slave = s.slave,
                       .function = uint8_t(i % 2 ? hal::lvdt::kModbusReadInput : hal::lvdt::kModbusReadHolding),
                       .address = s.address,
                       .order = s.order,
                       .scale = s.scale,
                       .status_register = s.status_register,
                       .timeout = 150ms,
                       .retries = 0,
                       .type = s.type,
                       .offset = s.offset};
    drivers.push_back(std::make_unique<ModbusLvdt>(*line.port, line.clock, c));
  }
  for (size_t i = 0; i < drivers.size(); ++i) {
    auto r = drivers[i]->read();
    ASSERT_TRUE(r.ok()) << "channel " << i << ": " << r.message();
    const double quantum = channels[i].sim.type == DataType::Float32 ? 1e-5 * std::fabs(channels[i].mm)
                                                                      : 0.5 * channels[i].sim.scale + 1e-9;
    EXPECT_NEAR(r->mm, channels[i].mm, quantum) << "channel " << i << " " << data_type_name(channels[i].sim.type);
  }

  // Slave 2 refuses once: its channel is that error, slave 1's channels read on.
  dev.set_exception(0x04, 1, 2);
  auto ex = drivers[4]->read();
  ASSERT_FALSE(ex.ok());
  EXPECT_EQ(ex.code(), SensorError::DeviceException);
  EXPECT_NE(ex.message().find("exception 4 from slave 2"), std::string::npos) << ex.message();
  EXPECT_TRUE(drivers[0]->read().ok());
  EXPECT_TRUE(drivers[4]->read().ok());

  // One channel silent (a broken cable to that conditioner input): a timeout for it only.
  dev.state(6).set_silent(true);
  auto quiet = drivers[6]->read();
  ASSERT_FALSE(quiet.ok());
  EXPECT_EQ(quiet.code(), SensorError::Timeout);
  EXPECT_NE(quiet.message().find("slave 2"), std::string::npos) << quiet.message();
  auto next = drivers[7]->read();
  ASSERT_TRUE(next.ok()) << next.message();
  EXPECT_NEAR(next->mm, 50.25, 1e-4);

  // A read across two channels' registers with a gap (slave 2, registers 4..19) is refused.
  ModbusLvdt gap(*line.port, line.clock, {.slave = 2, .address = 4, .status_register = false, .timeout = 150ms,
                                          .retries = 0, .type = DataType::Int32});
  auto g = gap.read();
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.message().find("exception 2"), std::string::npos) << g.message();
}

class PymodbusFraming : public ::testing::TestWithParam<const char*> {};

// pymodbus as an independent slave, its line set to each framing, every data type.
TEST_P(PymodbusFraming, EveryTypeAgainstPymodbus) {
  if (!rgbdmon_test::PymodbusPeer::available()) GTEST_SKIP() << rgbdmon_test::PymodbusPeer::skip_reason();
  const char* framing = GetParam();
  Line line;
  const std::string link = line.dir.file("ttyPYMODBUS");
  rgbdmon_test::PymodbusPeer peer(link, "5", "-2.5", framing);
  ASSERT_TRUE(peer.started()) << "pymodbus peer did not start";
  line.open(link, framing);
  const struct {
    uint16_t address;
    DataType type;
    WordOrder order;
    double scale, offset, want;
  } reads[] = {
      {0, DataType::Float32, WordOrder::HighFirst, 1, 0, -2.5},
      {10, DataType::Int16, WordOrder::HighFirst, 0.001, 0, -2.5},
      {11, DataType::Uint16, WordOrder::HighFirst, 0.01, -10, -2.5},
      {12, DataType::Int32, WordOrder::HighFirst, 0.0001, 0, -2.5},
      {14, DataType::Float32, WordOrder::LowFirst, 1, 0, -2.5},
      {16, DataType::Int32, WordOrder::LowFirst, 0.0001, 0, -2.5},
  };
  for (uint8_t function : {hal::lvdt::kModbusReadHolding, hal::lvdt::kModbusReadInput})
    for (const auto& c : reads) {
      ModbusLvdt lvdt(*line.port, line.clock,
                      {.slave = 5, .function = function, .address = c.address, .order = c.order, .scale = c.scale,
                       .status_register = false, .timeout = 500ms, .retries = 3, .type = c.type, .offset = c.offset});
      auto r = lvdt.read();
      ASSERT_TRUE(r.ok()) << framing << " register " << c.address << ": " << r.message();
      EXPECT_NEAR(r->mm, c.want, 1e-9) << framing << " register " << c.address;
    }
  // pymodbus' exception for a register it does not have is the channel's named error.
  ModbusLvdt missing(*line.port, line.clock, {.slave = 5, .address = 300, .timeout = 500ms, .retries = 0});
  auto m = missing.read();
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.code(), SensorError::DeviceException) << m.message();
}

INSTANTIATE_TEST_SUITE_P(AllFramings, PymodbusFraming, ::testing::Values("8N1", "8E1", "8O1", "8N2"));
