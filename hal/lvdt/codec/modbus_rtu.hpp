#pragma once
// Modbus RTU, the subset LVDT signal conditioners use: read holding (0x03) / input (0x04)
// registers, 32-bit floats over two registers, CRC-16/MODBUS (low byte first).
//   request : <slave> <fn> <addr hi> <addr lo> <count hi> <count lo> <crc lo> <crc hi>
//   response: <slave> <fn> <byte count = 2*count> <data...> <crc lo> <crc hi>
//   exception: <slave> <fn|0x80> <exception code> <crc lo> <crc hi>
// e.g. read 2 holding registers at 0 from slave 1: 01 03 00 00 00 02 C4 0B.
// Both directions are here: the drivers build requests and parse responses, the simulated
// devices parse requests and build responses. All buffers are fixed-size.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/protocol/protocol_error.hpp"

namespace hal::lvdt {

using core::Error;
using core::protocol::FeedState;
using core::protocol::ProtocolError;

constexpr uint8_t kModbusReadHolding = 0x03;
constexpr uint8_t kModbusReadInput = 0x04;
constexpr uint16_t kModbusMaxRegisters = 125;

// Which register carries the high 16 bits of an IEEE-754 float.
enum class WordOrder { HighFirst, LowFirst };  // ABCD ("big endian"), CDAB ("word swapped")

float modbus_float(uint16_t first, uint16_t second, WordOrder order);
std::array<uint16_t, 2> modbus_float_registers(float v, WordOrder order);

std::array<uint8_t, 8> modbus_read_request(uint8_t slave, uint8_t function, uint16_t address, uint16_t count);

// A response frame built into a fixed buffer; bytes() is the frame to send.
class ModbusFrame {
 public:
  static constexpr size_t kCapacity = 5 + 2 * kModbusMaxRegisters;
  std::span<const uint8_t> bytes() const { return {buf_.data(), len_}; }
  static ModbusFrame read_response(uint8_t slave, uint8_t function, std::span<const uint16_t> regs);
  static ModbusFrame exception(uint8_t slave, uint8_t function, uint8_t code);

 private:
  void put(uint8_t b) { buf_[len_++] = b; }
  void put_crc();
  std::array<uint8_t, kCapacity> buf_{};
  size_t len_ = 0;
};

// Parses a master's read request (device side), one byte at a time; the frame length is
// fixed (8 bytes). Frames for other slaves are consumed and ignored (NeedMore) — with
// kAnySlave every slave's frame is Complete and slave() says whose it is (a simulated bus
// of several slaves);
// unsupported functions are Error(WrongFunction) with function() set so the device can
// answer with an exception; bad CRC is Error(BadCrc).
class ModbusRequestParser {
 public:
  static constexpr uint8_t kAnySlave = 0;  // 0 is Modbus' broadcast address: never read from
  explicit ModbusRequestParser(uint8_t slave) : slave_(slave) {}
  FeedState feed(uint8_t byte);
  void reset() { len_ = 0; }
  uint8_t slave() const { return buf_[0]; }
  uint8_t function() const { return buf_[1]; }
  uint16_t address() const { return static_cast<uint16_t>(buf_[2] << 8 | buf_[3]); }
  uint16_t count() const { return static_cast<uint16_t>(buf_[4] << 8 | buf_[5]); }
  const Error<ProtocolError>& error() const { return error_; }

 private:
  uint8_t slave_;
  std::array<uint8_t, 8> buf_{};
  size_t len_ = 0;
  Error<ProtocolError> error_{ProtocolError::Garbage, {}};
};

// Parses the response to one read request (host side), one byte at a time. The frame
// length follows from the function byte (exception: 5 bytes) and the byte count.
// A frame from another slave or for another function is an error at once (RTU has no
// resync marker: the caller flushes the line before the next request).
class ModbusResponseParser {
 public:
  void expect(uint8_t slave, uint8_t function, uint16_t count);
  FeedState feed(uint8_t byte);
  size_t register_count() const { return count_; }
  uint16_t register_at(size_t i) const {
    return static_cast<uint16_t>(buf_[3 + 2 * i] << 8 | buf_[4 + 2 * i]);
  }
  uint8_t exception_code() const { return buf_[2]; }  // after Error(Exception)
  const Error<ProtocolError>& error() const { return error_; }

 private:
  FeedState fail_frame(ProtocolError code, std::string message);
  uint8_t slave_ = 1, function_ = kModbusReadHolding;
  uint16_t count_ = 0;
  std::array<uint8_t, ModbusFrame::kCapacity> buf_{};
  size_t len_ = 0;
  size_t want_ = 0;  // total frame length once known, else 0
  Error<ProtocolError> error_{ProtocolError::Garbage, {}};
};

}  // namespace hal::lvdt
