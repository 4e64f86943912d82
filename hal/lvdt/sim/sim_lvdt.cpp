#include "hal/lvdt/sim/sim_lvdt.hpp"

#include <termios.h>

#include <algorithm>
#include <cassert>
#include <array>
#include <string_view>
#include <thread>

namespace hal::lvdt::sim {

using core::protocol::FeedState;
using core::protocol::ProtocolError;

void SimLvdtState::set(double mm, LvdtStatus status) {
  std::lock_guard lock(mu_);
  reading_.value_mm = mm;
  reading_.status = status;
}

LvdtReading SimLvdtState::get() const {
  std::lock_guard lock(mu_);
  return reading_;
}

void SimLvdtState::set_silent(bool silent) {
  std::lock_guard lock(mu_);
  silent_ = silent;
}

bool SimLvdtState::silent() const {
  std::lock_guard lock(mu_);
  return silent_;
}

SimLvdtConfig sim_channel_for(const ModbusLvdtConfig& m) {
  SimLvdtConfig c;
  c.slave = m.slave;
  c.address = m.address;
  c.order = m.order;
  c.type = m.type;
  c.scale = m.scale;
  c.offset = m.offset;
  c.status_register = m.status_register;
  return c;
}

SimModbusLvdt::SimModbusLvdt(std::string link_path, SimLvdtConfig config, SimLineFraming framing)
    : SimModbusLvdt(std::move(link_path), std::span<const SimLvdtConfig>(&config, 1), framing) {}

SimModbusLvdt::SimModbusLvdt(std::string link_path, std::span<const SimLvdtConfig> channels, SimLineFraming framing)
    : SimSerialDevice(std::move(link_path)), framing_(framing) {
  assert(!channels.empty() && channels.size() <= kMaxChannels);
  count_ = std::min(channels.size(), kMaxChannels);
  std::copy_n(channels.begin(), count_, channels_.begin());
}

SimModbusLvdt::~SimModbusLvdt() { stop(); }

void SimModbusLvdt::set_exception(uint8_t code, int count, uint8_t slave) {
  std::lock_guard lock(mu_);
  exception_ = code;
  exception_count_ = count;
  exception_slave_ = slave;
}

void SimModbusLvdt::set_fault(ModbusFault f, int count, std::chrono::milliseconds late_by) {
  std::lock_guard lock(mu_);
  fault_ = f;
  fault_count_ = count;
  late_by_ = late_by;
}

bool SimModbusLvdt::framing_matches() const {
  unsigned cflag = 0;
  if (!line_cflag(cflag)) return true;  // powered off meanwhile: nothing to compare
  const bool odd = cflag & PARODD, two = cflag & CSTOPB;
  return odd == (framing_.parity == serial::Parity::Odd) && two == (framing_.stop_bits == 2);
}

std::optional<uint16_t> SimModbusLvdt::word(uint8_t slave, uint32_t r, size_t* channel) const {
  for (size_t i = 0; i < count_; ++i) {
    const SimLvdtConfig& c = channels_[i];
    const uint32_t width = register_count(c.type);
    if (c.slave != slave || r < c.address || r >= c.address + width + (c.status_register ? 1 : 0)) continue;
    *channel = i;
    const LvdtReading rd = states_[i].get();
    if (r == c.address + width)  // the status register
      return uint16_t((rd.status == LvdtStatus::NoProbe ? 1u : 0u) | (rd.status == LvdtStatus::OverRange ? 2u : 0u));
    const double value = rd.status == LvdtStatus::Ok ? (rd.value_mm - c.offset) / c.scale : 0.0;
    return encode_value(c.type, c.order, value)[r - c.address];
  }
  return std::nullopt;
}

void SimModbusLvdt::on_byte(uint8_t b) {
  const FeedState st = parser_.feed(b);
  if (st == FeedState::NeedMore) return;
  const uint8_t slave = parser_.slave();
  bool known = false;
  for (size_t i = 0; i < count_; ++i) known = known || channels_[i].slave == slave;
  if (!known) return;  // another slave on the bus (or a bad CRC: a real slave stays silent)
  if (!framing_matches()) {
    ++framing_errors_;
    return;
  }
  if (st == FeedState::Error) {
    if (parser_.error().code == ProtocolError::WrongFunction)
      send(ModbusFrame::exception(slave, parser_.function(), 0x01).bytes());  // illegal function
    return;
  }
  ModbusFault fault = ModbusFault::None;
  std::chrono::milliseconds late_by{0};
  {
    std::lock_guard lock(mu_);
    if (exception_count_ > 0 && (exception_slave_ == 0 || exception_slave_ == slave)) {
      --exception_count_;
      send(ModbusFrame::exception(slave, parser_.function(), exception_).bytes());
      return;
    }
    if (fault_count_ > 0) {
      --fault_count_;
      fault = fault_;
      late_by = late_by_;
    }
  }
  std::array<uint16_t, kModbusMaxRegisters> regs{};
  const uint32_t first = parser_.address(), count = parser_.count();
  if (count == 0 || count > kModbusMaxRegisters) {
    send(ModbusFrame::exception(slave, parser_.function(), 0x03).bytes());  // illegal data value
    return;
  }
  for (uint32_t i = 0; i < count; ++i) {
    size_t channel = 0;
    const auto w = word(slave, first + i, &channel);
    if (!w) {
      send(ModbusFrame::exception(slave, parser_.function(), 0x02).bytes());  // illegal address
      return;
    }
    if (states_[channel].silent()) return;
    regs[i] = *w;
  }
  if (fault == ModbusFault::Late) std::this_thread::sleep_for(late_by);
  const uint8_t from = fault == ModbusFault::WrongSlave ? uint8_t(slave + 1) : slave;
  const uint8_t function = fault != ModbusFault::WrongFunction ? parser_.function()
                           : parser_.function() == kModbusReadHolding ? kModbusReadInput : kModbusReadHolding;
  const auto reply = ModbusFrame::read_response(from, function, std::span<const uint16_t>(regs.data(), count));
  if (fault != ModbusFault::Corrupted) {
    send(reply.bytes());
    return;
  }
  std::array<uint8_t, ModbusFrame::kCapacity> bytes{};
  const auto frame = reply.bytes();
  std::copy(frame.begin(), frame.end(), bytes.begin());
  bytes[3] ^= 0x10;  // line noise flips a bit of the first data byte: the CRC no longer matches
  send(std::span<const uint8_t>(bytes.data(), frame.size()));
}

SimAsciiLvdt::SimAsciiLvdt(std::string link_path, SimLvdtConfig config)
    : SimSerialDevice(std::move(link_path)), config_(config) {}

SimAsciiLvdt::~SimAsciiLvdt() { stop(); }

void SimAsciiLvdt::on_byte(uint8_t b) {
  if (b != '\n') {
    if (len_ < line_.size()) line_[len_++] = static_cast<char>(b);
    return;
  }
  std::string_view line(line_.data(), len_);
  len_ = 0;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line != "?" || state_.silent()) return;
  LvdtReading r = state_.get();
  r.channel = config_.channel;
  char out[64];
  send(std::string_view(out, format_lvdt_line(r, out, sizeof out)));
}

}  // namespace hal::lvdt::sim
