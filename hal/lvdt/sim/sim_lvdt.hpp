#pragma once
// Simulated LVDT signal conditioners behind real ptys.
//
// SimModbusLvdt: Modbus RTU slaves on one line (an RS-485 bus), up to kMaxChannels
// channels, each at its own slave address and register A (functions 0x03 and 0x04 read
// the same map):
//   register A (, A+1) : the reading as the channel's data type, value = (mm - offset) / scale
//                        (int16/uint16 one register; int32/float32 two, in the word order)
//   the next register  : if status_register, flags: bit 0 = no probe, bit 1 = over-range
//                        (the value is 0 when a flag is set)
// A read must lie within one slave's channel registers, else exception 0x02 (illegal data
// address); reads for slaves without a channel get no reply. set_exception() makes the next
// replies (of one slave, or of all) an exception with the given code, set_fault() the next
// replies one of the line faults of ModbusFault; a silent channel's registers get no reply.
// The line's framing (parity, stop bits) is checked on every request as far as a Linux pty
// shows it: a pty keeps PARODD and CSTOPB but clears PARENB (drivers/tty/pty.c), so 8O1 and
// 8N2 are told apart from 8N1/8E1, 8E1 not from 8N1. A mismatch is silence, as on a real
// line where every character would be a framing or parity error (framing_errors() counts).
//
// SimAsciiLvdt: the ASCII line protocol of hal/lvdt/codec/lvdt_line.hpp ("?\r\n" ->
// "LVDT<n> +03.8412 mm\r\n" / "ERR NOPROBE\r\n" / "ERR OVERRANGE\r\n").
#include <array>
#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <span>

#include "hal/lvdt/codec/lvdt_line.hpp"
#include "hal/lvdt/codec/modbus_rtu.hpp"
#include "hal/lvdt/codec/register_value.hpp"
#include "hal/lvdt/displacement_sensor.hpp"
#include "hal/lvdt/modbus_lvdt.hpp"
#include "hal/serial/serial_port.hpp"
#include "hal/serial/sim/sim_serial_device.hpp"

namespace hal::lvdt::sim {

using serial::sim::SimSerialDevice;

struct SimLvdtConfig {  // one channel
  int channel = 1;                   // ASCII only: <n> of "LVDT<n>"
  uint8_t slave = 1;                 // Modbus only
  uint16_t address = 0;              // Modbus only: register A
  WordOrder order = WordOrder::HighFirst;  // Modbus only
  DataType type = DataType::Float32;       // Modbus only
  double scale = 1.0, offset = 0;          // Modbus only: value = (mm - offset) / scale
  bool status_register = true;             // Modbus only
};

// The simulated channel a driver configured with m reads.
SimLvdtConfig sim_channel_for(const ModbusLvdtConfig& m);

// The framing the simulated line expects (hal/serial/serial_framing.hpp names them).
struct SimLineFraming {
  serial::Parity parity = serial::Parity::None;
  int stop_bits = 1;
};

// The reading a simulated channel reports; thread-safe.
class SimLvdtState {
 public:
  void set(double mm, LvdtStatus status = LvdtStatus::Ok);
  LvdtReading get() const;
  void set_silent(bool silent);
  bool silent() const;

 private:
  mutable std::mutex mu_;
  LvdtReading reading_;
  bool silent_ = false;
};

// Line faults of the Modbus conditioner, each for the next `count` replies: a data bit
// flipped by line noise (the CRC fails), the reply after late_by, a well-formed reply from
// the next slave address, or for the other read function (0x03 <-> 0x04).
enum class ModbusFault { None, Corrupted, Late, WrongSlave, WrongFunction };

class SimModbusLvdt final : public SimSerialDevice {
 public:
  SimModbusLvdt(std::string link_path, SimLvdtConfig config, SimLineFraming framing = {});
  // channels.size() in 1 .. kMaxChannels.
  SimModbusLvdt(std::string link_path, std::span<const SimLvdtConfig> channels, SimLineFraming framing = {});
  ~SimModbusLvdt() override;
  SimLvdtState& state(size_t channel = 0) { return states_[channel]; }
  size_t channel_count() const { return count_; }
  // slave 0: every slave's next replies.
  void set_exception(uint8_t code, int count = 1, uint8_t slave = 0);
  void set_fault(ModbusFault f, int count = 1, std::chrono::milliseconds late_by = std::chrono::milliseconds(0));
  int framing_errors() const { return framing_errors_; }

 protected:
  void on_byte(uint8_t b) override;

 private:
  bool framing_matches() const;
  // The word at register r of slave, or nullopt; *channel = the channel it belongs to.
  std::optional<uint16_t> word(uint8_t slave, uint32_t r, size_t* channel) const;

  std::array<SimLvdtConfig, kMaxChannels> channels_{};
  size_t count_ = 0;
  SimLineFraming framing_;
  std::array<SimLvdtState, kMaxChannels> states_;
  ModbusRequestParser parser_{ModbusRequestParser::kAnySlave};
  std::mutex mu_;
  uint8_t exception_ = 0, exception_slave_ = 0;
  int exception_count_ = 0;
  ModbusFault fault_ = ModbusFault::None;
  int fault_count_ = 0;
  std::chrono::milliseconds late_by_{0};
  std::atomic<int> framing_errors_{0};
};

class SimAsciiLvdt final : public SimSerialDevice {
 public:
  SimAsciiLvdt(std::string link_path, SimLvdtConfig config);
  ~SimAsciiLvdt() override;
  SimLvdtState& state() { return state_; }

 protected:
  void on_byte(uint8_t b) override;

 private:
  SimLvdtConfig config_;
  SimLvdtState state_;
  std::array<char, 16> line_{};
  size_t len_ = 0;
};

}  // namespace hal::lvdt::sim
