// hal::lvdt's codecs (Modbus RTU, the ASCII LVDT line) against the byte layouts of the
// Modbus RTU documentation; byte-at-a-time feeding as the drivers and the fuzzers do.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <string_view>

#include "hal/lvdt/codec/lvdt_line.hpp"
#include "hal/lvdt/codec/modbus_rtu.hpp"
#include "hal/lvdt/codec/register_value.hpp"

using namespace hal::lvdt;

namespace {

// Feeds text byte by byte; returns the state after the last byte that was not NeedMore
// (or NeedMore if none was reached).
template <class P>
FeedState feed_all(P& p, std::string_view s) {
  FeedState last = FeedState::NeedMore;
  for (char c : s) {
    const FeedState st = p.feed(static_cast<uint8_t>(c));
    if (st != FeedState::NeedMore) last = st;
  }
  return last;
}

}  // namespace

TEST(ModbusRtu, RequestLayoutFromDocumentation) {
  const auto f = modbus_read_request(1, kModbusReadHolding, 0, 2);
  const std::array<uint8_t, 8> want{0x01, 0x03, 0x00, 0x00, 0x00, 0x02, 0xC4, 0x0B};
  EXPECT_EQ(f, want);
}

TEST(ModbusRtu, FloatWordOrders) {
  // 1.0f = 0x3F800000, -12.5f = 0xC1480000.
  EXPECT_EQ(modbus_float(0x3F80, 0x0000, WordOrder::HighFirst), 1.0f);
  EXPECT_EQ(modbus_float(0x0000, 0x3F80, WordOrder::LowFirst), 1.0f);
  const auto hi = modbus_float_registers(-12.5f, WordOrder::HighFirst);
  EXPECT_EQ(hi[0], 0xC148);
  EXPECT_EQ(hi[1], 0x0000);
  const auto lo = modbus_float_registers(-12.5f, WordOrder::LowFirst);
  EXPECT_EQ(modbus_float(lo[0], lo[1], WordOrder::LowFirst), -12.5f);
}

TEST(ModbusRtu, ResponseParsedByteAtATime) {
  const std::array<uint16_t, 3> regs{0x3F80, 0x0000, 0x0002};
  const auto frame = ModbusFrame::read_response(7, kModbusReadInput, regs);
  ModbusResponseParser p;
  p.expect(7, kModbusReadInput, 3);
  const auto bytes = frame.bytes();
  ASSERT_EQ(bytes.size(), 11u);
  for (size_t i = 0; i + 1 < bytes.size(); ++i) ASSERT_EQ(p.feed(bytes[i]), FeedState::NeedMore) << i;
  ASSERT_EQ(p.feed(bytes.back()), FeedState::Complete);
  EXPECT_EQ(p.register_at(0), 0x3F80);
  EXPECT_EQ(p.register_at(2), 0x0002);
}

TEST(ModbusRtu, ResponseErrors) {
  const std::array<uint16_t, 2> regs{1, 2};
  ModbusResponseParser p;
  auto run = [&](std::span<const uint8_t> b) {
    FeedState s = FeedState::NeedMore;
    for (uint8_t x : b)
      if ((s = p.feed(x)) != FeedState::NeedMore) break;
    return s;
  };
  p.expect(1, kModbusReadHolding, 2);
  EXPECT_EQ(run(ModbusFrame::read_response(2, kModbusReadHolding, regs).bytes()), FeedState::Error);
  EXPECT_EQ(p.error().code, ProtocolError::WrongSlave);
  p.expect(1, kModbusReadHolding, 2);
  EXPECT_EQ(run(ModbusFrame::read_response(1, kModbusReadInput, regs).bytes()), FeedState::Error);
  EXPECT_EQ(p.error().code, ProtocolError::WrongFunction);
  p.expect(1, kModbusReadHolding, 3);
  EXPECT_EQ(run(ModbusFrame::read_response(1, kModbusReadHolding, regs).bytes()), FeedState::Error);
  EXPECT_EQ(p.error().code, ProtocolError::BadLength);

  auto ok = ModbusFrame::read_response(1, kModbusReadHolding, regs);
  std::array<uint8_t, 9> corrupt{};
  std::copy(ok.bytes().begin(), ok.bytes().end(), corrupt.begin());
  corrupt[4] ^= 0x01;
  p.expect(1, kModbusReadHolding, 2);
  EXPECT_EQ(run(corrupt), FeedState::Error);
  EXPECT_EQ(p.error().code, ProtocolError::BadCrc);

  const auto ex = ModbusFrame::exception(1, kModbusReadHolding, 0x02);
  ASSERT_EQ(ex.bytes().size(), 5u);
  EXPECT_EQ(ex.bytes()[1], 0x83);
  p.expect(1, kModbusReadHolding, 2);
  EXPECT_EQ(run(ex.bytes()), FeedState::Error);
  EXPECT_EQ(p.error().code, ProtocolError::Exception);
  EXPECT_EQ(p.exception_code(), 0x02);
}

TEST(ModbusRtu, RequestParserOnDeviceSide) {
  ModbusRequestParser p(1);
  const auto req = modbus_read_request(1, kModbusReadInput, 0x0010, 3);
  FeedState s = FeedState::NeedMore;
  for (uint8_t b : req) s = p.feed(b);
  ASSERT_EQ(s, FeedState::Complete);
  EXPECT_EQ(p.function(), kModbusReadInput);
  EXPECT_EQ(p.address(), 0x0010);
  EXPECT_EQ(p.count(), 3);
  for (uint8_t b : modbus_read_request(9, kModbusReadInput, 0, 1)) s = p.feed(b);
  EXPECT_EQ(s, FeedState::NeedMore);  // another slave's frame: ignored
}

TEST(LvdtLine, ReadingsAndStates) {
  LvdtLineParser p;
  ASSERT_EQ(feed_all(p, "LVDT1 +03.8412 mm\r\n"), FeedState::Complete);
  EXPECT_EQ(p.reading().status, LvdtStatus::Ok);
  EXPECT_EQ(p.reading().channel, 1);
  EXPECT_DOUBLE_EQ(p.reading().value_mm, 3.8412);
  ASSERT_EQ(feed_all(p, "LVDT2 -10.5000 mm\n"), FeedState::Complete);
  EXPECT_DOUBLE_EQ(p.reading().value_mm, -10.5);
  ASSERT_EQ(feed_all(p, "ERR NOPROBE\r\n"), FeedState::Complete);
  EXPECT_EQ(p.reading().status, LvdtStatus::NoProbe);
  ASSERT_EQ(feed_all(p, "ERR OVERRANGE\r\n"), FeedState::Complete);
  EXPECT_EQ(p.reading().status, LvdtStatus::OverRange);
  for (const char* bad : {"LVDT1 3.8412 mm\r\n", "LVDT1 +3.84.12 mm\r\n", "LVDT1 +3.8412\r\n", "ERR FOO\r\n"}) {
    EXPECT_EQ(feed_all(p, bad), FeedState::Error) << bad;
    EXPECT_EQ(p.error().code, ProtocolError::Garbage);
  }
  EXPECT_EQ(feed_all(p, std::string(200, 'x') + "\n"), FeedState::Error);
  EXPECT_EQ(p.error().code, ProtocolError::Overlong);
}

TEST(LvdtLine, FormatRoundTrip) {
  char buf[64];
  const size_t n = format_lvdt_line({LvdtStatus::Ok, 3, -0.25}, buf, sizeof buf);
  EXPECT_EQ(std::string_view(buf, n), "LVDT3 -00.2500 mm\r\n");
  LvdtLineParser p;
  ASSERT_EQ(feed_all(p, std::string_view(buf, n)), FeedState::Complete);
  EXPECT_DOUBLE_EQ(p.reading().value_mm, -0.25);
}

TEST(ModbusRtu, RequestParserForEverySlaveOfABus) {
  ModbusRequestParser p(ModbusRequestParser::kAnySlave);
  FeedState s = FeedState::NeedMore;
  for (uint8_t b : modbus_read_request(9, kModbusReadHolding, 0x20, 1)) s = p.feed(b);
  ASSERT_EQ(s, FeedState::Complete);
  EXPECT_EQ(p.slave(), 9);
  for (uint8_t b : modbus_read_request(247, kModbusReadInput, 0, 2)) s = p.feed(b);
  ASSERT_EQ(s, FeedState::Complete);
  EXPECT_EQ(p.slave(), 247);
  EXPECT_EQ(p.function(), kModbusReadInput);
}

TEST(RegisterValue, EveryTypeDecodesItsLayout) {
  EXPECT_EQ(register_count(DataType::Int16), 1);
  EXPECT_EQ(register_count(DataType::Uint16), 1);
  EXPECT_EQ(register_count(DataType::Int32), 2);
  EXPECT_EQ(register_count(DataType::Float32), 2);
  const uint16_t neg[] = {0xFB2E};  // -1234
  EXPECT_EQ(decode_value(DataType::Int16, WordOrder::HighFirst, neg), -1234);
  EXPECT_EQ(decode_value(DataType::Uint16, WordOrder::HighFirst, neg), 64302);
  const uint16_t i32_hi[] = {0xFFFE, 0x1DC0};  // -123456 = 0xFFFE1DC0, high word first
  const uint16_t i32_lo[] = {0x1DC0, 0xFFFE};
  EXPECT_EQ(decode_value(DataType::Int32, WordOrder::HighFirst, i32_hi), -123456);
  EXPECT_EQ(decode_value(DataType::Int32, WordOrder::LowFirst, i32_lo), -123456);
  const uint16_t f_lo[] = {0x0000, 0xC148};  // -12.5f word-swapped
  EXPECT_EQ(decode_value(DataType::Float32, WordOrder::LowFirst, f_lo), -12.5);
  for (DataType t : {DataType::Int16, DataType::Uint16, DataType::Int32, DataType::Float32})
    for (WordOrder o : {WordOrder::HighFirst, WordOrder::LowFirst}) {
      const auto regs = encode_value(t, o, 1234.0);
      EXPECT_EQ(decode_value(t, o, std::span(regs.data(), register_count(t))), 1234.0) << data_type_name(t);
      EXPECT_EQ(data_type_from_name(data_type_name(t)), t);
    }
  EXPECT_FALSE(data_type_from_name("int8"));
  EXPECT_FALSE(data_type_from_name("FLOAT32"));
}

TEST(RegisterValue, IntegersRoundAndSaturate) {
  const auto enc = [](DataType t, double v) {
    const auto r = encode_value(t, WordOrder::HighFirst, v);
    return decode_value(t, WordOrder::HighFirst, std::span(r.data(), register_count(t)));
  };
  EXPECT_EQ(enc(DataType::Int16, 1e9), 32767);
  EXPECT_EQ(enc(DataType::Int16, -1e9), -32768);
  EXPECT_EQ(enc(DataType::Uint16, -5), 0);
  EXPECT_EQ(enc(DataType::Uint16, 70000), 65535);
  EXPECT_EQ(enc(DataType::Int32, 2.6), 3);
  EXPECT_EQ(enc(DataType::Int32, -1e12), -2147483648.0);
  EXPECT_EQ(enc(DataType::Int16, std::nan("")), 0);
}
