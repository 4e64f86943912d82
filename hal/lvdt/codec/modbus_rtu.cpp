#include "hal/lvdt/codec/modbus_rtu.hpp"

#include <cstring>

#include "core/common/strings.hpp"
#include "core/protocol/crc16.hpp"

using core::protocol::crc16_modbus;

namespace hal::lvdt {

using core::fail;
using core::strprintf;

float modbus_float(uint16_t first, uint16_t second, WordOrder order) {
  const uint32_t hi = order == WordOrder::HighFirst ? first : second;
  const uint32_t lo = order == WordOrder::HighFirst ? second : first;
  const uint32_t bits = hi << 16 | lo;
  float v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

std::array<uint16_t, 2> modbus_float_registers(float v, WordOrder order) {
  uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  const auto hi = static_cast<uint16_t>(bits >> 16), lo = static_cast<uint16_t>(bits & 0xFFFFu);
  return order == WordOrder::HighFirst ? std::array<uint16_t, 2>{hi, lo} : std::array<uint16_t, 2>{lo, hi};
}

std::array<uint8_t, 8> modbus_read_request(uint8_t slave, uint8_t function, uint16_t address, uint16_t count) {
  std::array<uint8_t, 8> f{slave,
                           function,
                           static_cast<uint8_t>(address >> 8),
                           static_cast<uint8_t>(address & 0xFF),
                           static_cast<uint8_t>(count >> 8),
                           static_cast<uint8_t>(count & 0xFF),
                           0,
                           0};
  const uint16_t crc = crc16_modbus(f.data(), 6);
  f[6] = static_cast<uint8_t>(crc & 0xFF);
  f[7] = static_cast<uint8_t>(crc >> 8);
  return f;
}

void ModbusFrame::put_crc() {
  const uint16_t crc = crc16_modbus(buf_.data(), len_);
  put(static_cast<uint8_t>(crc & 0xFF));
  put(static_cast<uint8_t>(crc >> 8));
}

ModbusFrame ModbusFrame::read_response(uint8_t slave, uint8_t function, std::span<const uint16_t> regs) {
  assert(regs.size() <= kModbusMaxRegisters);
  ModbusFrame f;
  f.put(slave);
  f.put(function);
  f.put(static_cast<uint8_t>(2 * regs.size()));
  for (uint16_t r : regs) {
    f.put(static_cast<uint8_t>(r >> 8));
    f.put(static_cast<uint8_t>(r & 0xFF));
  }
  f.put_crc();
  return f;
}

ModbusFrame ModbusFrame::exception(uint8_t slave, uint8_t function, uint8_t code) {
  ModbusFrame f;
  f.put(slave);
  f.put(static_cast<uint8_t>(function | 0x80));
  f.put(code);
  f.put_crc();
  return f;
}

FeedState ModbusRequestParser::feed(uint8_t byte) {
  buf_[len_++] = byte;
  if (len_ < buf_.size()) return FeedState::NeedMore;
  len_ = 0;
  const uint16_t crc = crc16_modbus(buf_.data(), 6);
  if ((crc & 0xFF) != buf_[6] || (crc >> 8) != buf_[7]) {
    error_ = fail(ProtocolError::BadCrc, strprintf("Modbus request CRC %02X%02X, computed %04X", buf_[7], buf_[6], crc));
    return FeedState::Error;
  }
  if (slave_ != kAnySlave && buf_[0] != slave_) return FeedState::NeedMore;  // addressed to another slave
  if (buf_[1] != kModbusReadHolding && buf_[1] != kModbusReadInput) {
    error_ = fail(ProtocolError::WrongFunction, strprintf("Modbus function 0x%02X not supported", buf_[1]));
    return FeedState::Error;
  }
  return FeedState::Complete;
}

void ModbusResponseParser::expect(uint8_t slave, uint8_t function, uint16_t count) {
  assert(count <= kModbusMaxRegisters);
  slave_ = slave;
  function_ = function;
  count_ = count;
  len_ = 0;
  want_ = 0;
}

FeedState ModbusResponseParser::fail_frame(ProtocolError code, std::string message) {
  error_ = Error<ProtocolError>{code, std::move(message)};
  len_ = 0;
  want_ = 0;
  return FeedState::Error;
}

FeedState ModbusResponseParser::feed(uint8_t byte) {
  buf_[len_++] = byte;
  if (len_ == 1) {
    if (byte != slave_)
      return fail_frame(ProtocolError::WrongSlave,
                        strprintf("Modbus response from slave %u, expected slave %u", byte, slave_));
    return FeedState::NeedMore;
  }
  if (len_ == 2) {
    if (byte == (function_ | 0x80)) {
      want_ = 5;
    } else if (byte != function_) {
      return fail_frame(ProtocolError::WrongFunction,
                        strprintf("Modbus response for function 0x%02X, expected 0x%02X", byte, function_));
    }
    return FeedState::NeedMore;
  }
  if (len_ == 3 && want_ == 0) {
    if (byte != 2 * count_)
      return fail_frame(ProtocolError::BadLength,
                        strprintf("Modbus response byte count %u, expected %u", byte, 2u * count_));
    want_ = 5 + size_t{byte};
  }
  if (want_ == 0 || len_ < want_) return FeedState::NeedMore;

  const uint16_t crc = crc16_modbus(buf_.data(), want_ - 2);
  const size_t n = want_;
  const bool exception = buf_[1] & 0x80;
  if ((crc & 0xFF) != buf_[n - 2] || (crc >> 8) != buf_[n - 1])
    return fail_frame(ProtocolError::BadCrc,
                      strprintf("Modbus response CRC %02X%02X, computed %04X", buf_[n - 1], buf_[n - 2], crc));
  len_ = 0;
  want_ = 0;
  if (exception) {
    error_ = fail(ProtocolError::Exception,
                  strprintf("Modbus exception %u from slave %u (function 0x%02X)", buf_[2], slave_, function_));
    return FeedState::Error;
  }
  return FeedState::Complete;
}

}  // namespace hal::lvdt
