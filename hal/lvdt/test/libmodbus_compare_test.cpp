// The hand-written Modbus RTU codec (hal/lvdt/codec) beside Debian's libmodbus 3.1.6
// (docs/lvdt.md, "Our codec or libmodbus"): the same requests against the same simulated
// slave on a pty in every framing, and libmodbus as the slave for our driver; how each
// reports a CRC error, a timeout and an exception reply; the round trip of both.
// Built only where pkg-config finds libmodbus (scripts/setup installs libmodbus-dev); the
// product does not link libmodbus.
#include <gtest/gtest.h>
#include <modbus.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <thread>

#include "hal/clock/clock.hpp"
#include "hal/lvdt/modbus_lvdt.hpp"
#include "hal/lvdt/sim/sim_lvdt.hpp"
#include "hal/serial/serial_framing.hpp"
#include "hal/serial/termios_serial_port.hpp"
#include "hal/serial/sim/pty.hpp"
#include "tests/support/temp_dir.hpp"

using namespace std::chrono_literals;
using hal::lvdt::ModbusLvdt;
using hal::lvdt::SensorError;

namespace {

struct Ctx {  // a libmodbus RTU master
  modbus_t* ctx = nullptr;
  Ctx(const std::string& path, const char* framing) {
    hal::serial::SerialConfig c;
    EXPECT_TRUE(hal::serial::set_framing(framing, c));
    const char parity = c.parity == hal::serial::Parity::None ? 'N' : c.parity == hal::serial::Parity::Even ? 'E' : 'O';
    ctx = modbus_new_rtu(path.c_str(), 9600, parity, 8, c.stop_bits);
    EXPECT_NE(ctx, nullptr);
    modbus_set_slave(ctx, 1);
    modbus_set_response_timeout(ctx, 0, 150000);
    EXPECT_EQ(modbus_connect(ctx), 0) << modbus_strerror(errno);
  }
  ~Ctx() {
    modbus_close(ctx);
    modbus_free(ctx);
  }
};

}  // namespace

class LibmodbusFraming : public ::testing::TestWithParam<const char*> {};

TEST_P(LibmodbusFraming, SameRequestsSameSlaveSameAnswers) {
  const char* framing = GetParam();
  rgbdmon_test::TempDir dir;
  hal::serial::SerialConfig sc;
  ASSERT_TRUE(hal::serial::set_framing(framing, sc));
  hal::lvdt::sim::SimModbusLvdt dev(dir.file("ttyLVDT"), hal::lvdt::sim::SimLvdtConfig{.slave = 1},
                               hal::lvdt::sim::SimLineFraming{sc.parity, sc.stop_bits});
  ASSERT_TRUE(dev.start().ok());
  dev.state().set(3.8412);

  Ctx lib(dev.path(), framing);
  uint16_t regs[3] = {};
  ASSERT_EQ(modbus_read_registers(lib.ctx, 0, 3, regs), 3) << framing << ": " << modbus_strerror(errno);
  ASSERT_EQ(modbus_read_input_registers(lib.ctx, 0, 3, regs), 3) << modbus_strerror(errno);
  EXPECT_FLOAT_EQ(modbus_get_float_abcd(regs), 3.8412f);
  EXPECT_EQ(regs[2], 0);
  EXPECT_EQ(dev.framing_errors(), 0);

  sc.path = dev.path();
  hal::clock::SteadyClock clock;
  hal::serial::TermiosSerialPort port(sc, clock);
  const auto opened = port.open();
  ASSERT_TRUE(opened.ok()) << opened.message();
  ModbusLvdt ours(port, clock, {.slave = 1, .timeout = 150ms, .retries = 0});
  auto r = ours.read();
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(float(r->mm), modbus_get_float_abcd(regs));

  // A flipped bit: libmodbus says EMBBADCRC, ours BadCrc as a Protocol error.
  dev.set_fault(hal::lvdt::sim::ModbusFault::Corrupted, 1);
  EXPECT_EQ(modbus_read_registers(lib.ctx, 0, 3, regs), -1);
  EXPECT_EQ(errno, EMBBADCRC) << modbus_strerror(errno);
  modbus_flush(lib.ctx);
  dev.set_fault(hal::lvdt::sim::ModbusFault::Corrupted, 1);
  auto crc = ours.read();
  ASSERT_FALSE(crc.ok());
  EXPECT_EQ(crc.code(), SensorError::Protocol);
  EXPECT_NE(crc.message().find("CRC"), std::string::npos) << crc.message();

  // An exception reply: libmodbus EMBXSFAIL (code 4), ours DeviceException naming it.
  dev.set_exception(0x04, 1);
  EXPECT_EQ(modbus_read_registers(lib.ctx, 0, 3, regs), -1);
  EXPECT_EQ(errno, EMBXSFAIL) << modbus_strerror(errno);
  dev.set_exception(0x04, 1);
  auto ex = ours.read();
  ASSERT_FALSE(ex.ok());
  EXPECT_EQ(ex.code(), SensorError::DeviceException);

  // Silence: libmodbus ETIMEDOUT, ours Timeout.
  dev.state().set_silent(true);
  EXPECT_EQ(modbus_read_registers(lib.ctx, 0, 3, regs), -1);
  EXPECT_EQ(errno, ETIMEDOUT) << modbus_strerror(errno);
  auto quiet = ours.read();
  ASSERT_FALSE(quiet.ok());
  EXPECT_EQ(quiet.code(), SensorError::Timeout);
  dev.state().set_silent(false);

  // Round trip of 200 reads each on the same pty (no baud-rate delay: CPU and scheduling).
  const auto time = [](auto&& read) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < 200; ++i) read();
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / 200;
  };
  int lib_ok = 0, our_ok = 0;
  const double lib_us = time([&] { lib_ok += modbus_read_registers(lib.ctx, 0, 3, regs) == 3; });
  const double our_us = time([&] { our_ok += ours.read().ok(); });
  EXPECT_EQ(lib_ok, 200);
  EXPECT_EQ(our_ok, 200);
  std::printf("[ figure ] %s round trip, mean of 200: libmodbus %.0f us, hal::lvdt %.0f us\n", framing, lib_us, our_us);
}

INSTANTIATE_TEST_SUITE_P(AllFramings, LibmodbusFraming, ::testing::Values("8N1", "8E1", "8O1", "8N2"));

// A null-modem cable: two ptys whose masters a thread joins (as hal/lvdt/test/pymodbus_peer.py).
struct NullModem {
  hal::serial::sim::Pty a, b;
  std::atomic<bool> stop{false};
  std::thread pump;
  NullModem() {
    auto pa = hal::serial::sim::Pty::open(), pb = hal::serial::sim::Pty::open();
    EXPECT_TRUE(pa && pb);
    if (!pa || !pb) return;
    a = std::move(*pa);
    b = std::move(*pb);
    pump = std::thread([this] {
      while (!stop) {
        pollfd fds[2] = {{a.master_fd(), POLLIN, 0}, {b.master_fd(), POLLIN, 0}};
        if (::poll(fds, 2, 20) <= 0) continue;
        for (int i = 0; i < 2; ++i) {
          if (!(fds[i].revents & POLLIN)) continue;
          uint8_t buf[256];
          const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
          if (n > 0) (void)!::write(fds[1 - i].fd, buf, size_t(n));
        }
      }
    });
  }
  ~NullModem() {
    stop = true;
    if (pump.joinable()) pump.join();
  }
};

// libmodbus as the slave (modbus_receive / modbus_reply) for our driver.
TEST(Libmodbus, OurDriverAgainstALibmodbusSlave) {
  NullModem cable;
  modbus_t* slave = modbus_new_rtu(cable.a.slave_path().c_str(), 9600, 'E', 8, 1);
  ASSERT_NE(slave, nullptr);
  modbus_set_slave(slave, 4);
  ASSERT_EQ(modbus_connect(slave), 0) << modbus_strerror(errno);
  modbus_mapping_t* map = modbus_mapping_new(0, 0, 16, 16);
  ASSERT_NE(map, nullptr);
  // libmodbus 3.1.6's modbus_set_float_abcd() is not the inverse of its
  // modbus_get_float_abcd() on a little-endian host: it writes the float's bytes in memory
  // order, -12.5f (0xC1480000) as 0x48C1 0x0000 (BADC), where get_float_abcd() and every
  // ABCD device read 0xC148 0x0000. Measured here, then the registers set by hand.
  modbus_set_float_abcd(-12.5f, map->tab_registers);
  const uint16_t lib_abcd[2] = {map->tab_registers[0], map->tab_registers[1]};
  map->tab_registers[0] = 0xC148;
  map->tab_registers[1] = 0x0000;
  EXPECT_FLOAT_EQ(modbus_get_float_abcd(map->tab_registers), -12.5f);
  map->tab_registers[2] = 0;
  map->tab_input_registers[5] = static_cast<uint16_t>(-321);
  std::atomic<bool> stop{false};
  std::thread server([&] {
    uint8_t req[MODBUS_RTU_MAX_ADU_LENGTH];
    modbus_set_indication_timeout(slave, 0, 50000);
    while (!stop) {
      const int n = modbus_receive(slave, req);
      if (n > 0) modbus_reply(slave, req, n, map);
    }
  });
  hal::clock::SteadyClock clock;
  hal::serial::SerialConfig sc{.path = cable.b.slave_path(), .baud = 9600};
  hal::serial::set_framing("8E1", sc);
  hal::serial::TermiosSerialPort port(sc, clock);
  const auto opened = port.open();
  ModbusLvdt hold(port, clock, {.slave = 4, .timeout = 300ms, .retries = 2});
  auto h = hold.read();
  ModbusLvdt input(port, clock, {.slave = 4, .function = hal::lvdt::kModbusReadInput, .address = 5,
                                 .scale = 0.01, .status_register = false, .timeout = 300ms, .retries = 2,
                                 .type = hal::lvdt::DataType::Int16});
  auto in = input.read();
  ModbusLvdt beyond(port, clock, {.slave = 4, .address = 15, .timeout = 300ms, .retries = 0});
  auto b = beyond.read();
  stop = true;
  server.join();
  modbus_mapping_free(map);
  modbus_close(slave);
  modbus_free(slave);
  if (std::endian::native == std::endian::little) {
    EXPECT_EQ(lib_abcd[0], 0x48C1);
    EXPECT_EQ(lib_abcd[1], 0x0000);
  }
  ASSERT_TRUE(opened.ok()) << opened.message();
  ASSERT_TRUE(h.ok()) << h.message();
  EXPECT_DOUBLE_EQ(h->mm, -12.5);
  ASSERT_TRUE(in.ok()) << in.message();
  EXPECT_NEAR(in->mm, -3.21, 1e-9);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.code(), SensorError::DeviceException) << b.message();  // libmodbus: illegal data address
}
