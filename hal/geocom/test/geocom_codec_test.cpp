// hal::geocom::codec against the byte layouts of the GeoCOM documentation (the manual's
// examples in shared/fixtures/README.md), fed byte by byte.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <string_view>

#include "core/protocol/crc16.hpp"
#include "hal/geocom/codec/geocom_parser.hpp"
#include "hal/geocom/codec/geocom_request.hpp"
#include "hal/geocom/codec/geocom_return_code.hpp"

using namespace hal::geocom::codec;
using core::protocol::crc16_arc;
using core::protocol::FeedState;
using core::protocol::ProtocolError;

namespace {

// Feeds text byte by byte; returns the state after the last byte that was not NeedMore
// (or NeedMore if none was reached).
template <class P>
FeedState feed_all(P& p, std::string_view s, int* events = nullptr) {
  FeedState last = FeedState::NeedMore;
  for (char c : s) {
    const FeedState st = p.feed(static_cast<uint8_t>(c));
    if (st != FeedState::NeedMore) {
      last = st;
      if (events) ++*events;
    }
  }
  return last;
}

std::string with_crc_reply(const std::string& head, const std::string& body) {
  // head "%R1P,0,7", body ":0,1.5" -> "%R1P,0,7,<crc>:0,1.5\r\n"
  const std::string covered = head + body;
  const uint16_t crc = crc16_arc(covered.data(), covered.size());
  return head + "," + std::to_string(crc) + body + "\r\n";
}

}  // namespace

TEST(GeoComRequest, ManualExampleAndParameters) {
  GeoComRequest r;
  auto a = r.begin(5008).finish();
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(*a, "%R1Q,5008:\r\n");

  auto b = r.begin(9027, 3).add_double(1.5).add_double(1.25).add_int(0).add_int(0).add_int(0).finish();
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(*b, "%R1Q,9027,3:1.5,1.25,0,0,0\r\n");

  auto c = r.begin(23622, 1).add_string("img").add_byte(0x2f).finish();
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(*c, "%R1Q,23622,1:\"img\",'2F'\r\n");
}

TEST(GeoComRequest, CrcCoversLineWithoutCrcField) {
  GeoComRequest r;
  auto a = r.begin(2108, 5, true).add_int(5000).add_int(1).finish();
  ASSERT_TRUE(a.ok());
  const std::string covered = "%R1Q,2108,5:5000,1";
  const uint16_t crc = crc16_arc(covered.data(), covered.size());
  EXPECT_EQ(*a, "%R1Q,2108,5," + std::to_string(crc) + ":5000,1\r\n");

  // The device side accepts it and sees the parameters.
  GeoComParser dev(GeoComKind::Request);
  ASSERT_EQ(feed_all(dev, *a), FeedState::Complete);
  EXPECT_EQ(dev.frame().rpc, 2108);
  EXPECT_EQ(dev.frame().trid, 5);
  EXPECT_TRUE(dev.frame().had_crc);
  ASSERT_EQ(dev.frame().size(), 2u);
  EXPECT_EQ(*dev.frame().int_at(0), 5000);
}

TEST(GeoComRequest, ReplyLinesForTheSimulatedInstrument) {
  GeoComRequest r;
  auto a = r.begin_reply(0, 0, false, 0).add_int(1996).add_byte(0x07).add_byte(0x19).add_byte(0x10).add_byte(0x13)
               .add_byte(0x2f).finish();
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(*a, "%R1P,0,0:0,1996,'07','19','10','13','2F'\r\n");  // the manual's example
  auto b = r.begin_reply(0, 9, true, 1293).finish();
  ASSERT_TRUE(b.ok());
  GeoComParser p;
  p.expect_trid(9);
  ASSERT_EQ(feed_all(p, *b), FeedState::Complete);
  EXPECT_TRUE(p.frame().had_crc);
  EXPECT_EQ(p.frame().rc, 1293);
}

TEST(GeoComRequest, OverflowIsCapacityError) {
  GeoComRequest r;
  r.begin(1);
  for (int i = 0; i < 100; ++i) r.add_double(1.234567890123);
  auto a = r.finish();
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.code(), ProtocolError::Capacity);
  EXPECT_NE(a.message().find("RPC 1"), std::string::npos);
}

TEST(GeoComParser, ManualExampleByteAtATime) {
  GeoComParser p;
  const std::string_view line = "%R1P,0,0:0,1996,'07','19','10','13','2f'\r\n";
  for (size_t i = 0; i + 1 < line.size(); ++i) ASSERT_EQ(p.feed(static_cast<uint8_t>(line[i])), FeedState::NeedMore);
  ASSERT_EQ(p.feed('\n'), FeedState::Complete);
  const GeoComFrame& f = p.frame();
  EXPECT_EQ(f.comrc, 0);
  EXPECT_EQ(f.trid, 0);
  EXPECT_EQ(f.rc, 0);
  ASSERT_EQ(f.size(), 6u);
  EXPECT_EQ(*f.int_at(0), 1996);
  EXPECT_EQ(*f.byte_at(1), 0x07);
  EXPECT_EQ(*f.byte_at(2), 0x19);
  EXPECT_EQ(*f.byte_at(5), 0x2f);
  EXPECT_FALSE(f.byte_at(0).ok());
  EXPECT_EQ(f.byte_at(0).code(), ProtocolError::BadValue);
}

TEST(GeoComParser, ValuesDoublesStringsAndNoValues) {
  GeoComParser p;
  ASSERT_EQ(feed_all(p, "%R1P,0,4:0,0.785398163397448,1.5707963267949,12.3456\r\n"), FeedState::Complete);
  EXPECT_NEAR(*p.frame().double_at(0), M_PI / 4, 1e-12);
  EXPECT_NEAR(*p.frame().double_at(2), 12.3456, 1e-12);
  ASSERT_EQ(feed_all(p, "%R1P,0,5:0,\"TS16, 1\"\r\n"), FeedState::Complete);
  ASSERT_EQ(p.frame().size(), 1u);
  EXPECT_EQ(*p.frame().string_at(0), "TS16, 1");
  ASSERT_EQ(feed_all(p, "%R1P,0,6:1293\r\n"), FeedState::Complete);
  EXPECT_EQ(p.frame().rc, 1293);
  EXPECT_EQ(p.frame().size(), 0u);
  EXPECT_STREQ(geocom_rc_name(p.frame().rc), "TMC_BUSY");
}

TEST(GeoComParser, ComErrorWithoutReturnCode) {
  GeoComParser p;
  ASSERT_EQ(feed_all(p, "%R1P,3077,4:\r\n"), FeedState::Complete);
  EXPECT_EQ(p.frame().comrc, 3077);
  EXPECT_EQ(p.frame().rc, 3077);
  EXPECT_EQ(feed_all(p, "%R1P,0,4:\r\n"), FeedState::Error);  // no rc without a COM error
}

TEST(GeoComParser, GarbageThenRecovers) {
  GeoComParser p;
  int events = 0;
  EXPECT_EQ(feed_all(p, "\x01\x7fhello world\r\n", &events), FeedState::Error);
  EXPECT_EQ(events, 1);
  EXPECT_EQ(p.error().code, ProtocolError::Garbage);
  EXPECT_EQ(feed_all(p, "%R1P,0,1:zz\r\n"), FeedState::Error);  // bad return code
  EXPECT_EQ(p.error().code, ProtocolError::Garbage);
  EXPECT_EQ(feed_all(p, "%R1P,0,1:0,7\r\n"), FeedState::Complete);
  EXPECT_EQ(*p.frame().int_at(0), 7);
}

TEST(GeoComParser, OverlongLineIsReportedOnceThenDropped) {
  GeoComParser p;
  int events = 0;
  std::string big = "%R1P,0,1:0," + std::string(2000, '9') + "\r\n";
  EXPECT_EQ(feed_all(p, big, &events), FeedState::Error);
  EXPECT_EQ(events, 1);
  EXPECT_EQ(p.error().code, ProtocolError::Overlong);
  EXPECT_EQ(feed_all(p, "%R1P,0,1:0\r\n"), FeedState::Complete);
}

TEST(GeoComParser, CrcCheckedWhenPresent) {
  GeoComParser p;
  const std::string good = with_crc_reply("%R1P,0,7", ":0,1.5");
  ASSERT_EQ(feed_all(p, good), FeedState::Complete);
  EXPECT_TRUE(p.frame().had_crc);
  EXPECT_DOUBLE_EQ(*p.frame().double_at(0), 1.5);
  std::string bad = good;
  bad[bad.size() - 3] = '6';  // corrupt the value, keep the CRC
  EXPECT_EQ(feed_all(p, bad), FeedState::Error);
  EXPECT_EQ(p.error().code, ProtocolError::BadCrc);
}

TEST(GeoComParser, WrongTransactionId) {
  GeoComParser p;
  p.expect_trid(3);
  EXPECT_EQ(feed_all(p, "%R1P,0,2:0\r\n"), FeedState::Error);
  EXPECT_EQ(p.error().code, ProtocolError::WrongTransaction);
  EXPECT_NE(p.error().message.find("transaction 2, expected 3"), std::string::npos);
  EXPECT_EQ(p.frame().trid, 2);
  EXPECT_EQ(feed_all(p, "%R1P,0,3:0\r\n"), FeedState::Complete);
}

TEST(GeoComReturnCodes, NamesAndValidity) {
  EXPECT_STREQ(geocom_rc_name(0), "GRC_OK");
  EXPECT_STREQ(geocom_rc_name(1283), "TMC_NO_FULL_CORRECTION");
  EXPECT_STREQ(geocom_rc_name(1284), "TMC_ACCURACY_GUARANTEE");
  EXPECT_STREQ(geocom_rc_name(1285), "TMC_ANGLE_OK");
  EXPECT_STREQ(geocom_rc_name(3077), "GRC_COM_TIMEDOUT");
  EXPECT_STREQ(geocom_rc_name(4242), "GRC_UNKNOWN");
  EXPECT_TRUE(geocom_measurement_valid(1284));
  EXPECT_FALSE(geocom_measurement_valid(1285));
  EXPECT_FALSE(geocom_measurement_valid(1293));
}
