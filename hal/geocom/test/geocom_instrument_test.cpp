// GeoComInstrument through the real libserialport driver against SimGeoComDevice on a pty.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "hal/geocom/codec/geocom_parser.hpp"
#include "hal/geocom/codec/geocom_request.hpp"
#include "hal/geocom/test/geocom_on_pty.hpp"

using namespace std::chrono_literals;
using hal::instrument::InstrumentError;
using hal::geocom::sim::GeoComFault;

namespace {

constexpr std::array<double, 3> kTarget{10.0, 20.0, 4.5};  // E, N, H; station at origin, hi 1.5

class GeoComTest : public rgbdmon_test::GeoComOnPty {
 protected:
  void SetUp() override { start(false); }

  void start(bool crc) {
    hal::geocom::sim::SimGeoComScene scene;
    scene.station = {0, 0, 0, 1.5};
    scene.targets = {kTarget, {-5, 5, 1.5}};
    open("ttyGEOCOM", scene,
         hal::geocom::GeoComConfig{.reply_timeout = 150ms, .retries = 1, .busy_delay = 10ms, .use_crc = crc});
  }

  void restart_with_crc() {
    inst_.reset();
    port_.reset();
    dev_.reset();
    start(true);
  }

  hal::geocom::GeoComInstrument& inst() { return *inst_; }
};

// Direction from the tilt axis (station H + hi) to a point.
hal::instrument::Angles direction_to(const std::array<double, 3>& p, double hi = 1.5) {
  const double de = p[0], dn = p[1], dh = p[2] - hi;
  return {std::atan2(de, dn), std::acos(dh / std::sqrt(de * de + dn * dn + dh * dh))};
}

}  // namespace

TEST_F(GeoComTest, Ping) {
  auto t = inst().ping();
  ASSERT_TRUE(t.ok()) << t.message();
  EXPECT_EQ(t->year, 2026);
  EXPECT_EQ(t->month, 12);
  EXPECT_EQ(t->second, 6);
}

TEST_F(GeoComTest, PositionThenMeasure) {
  const auto dir = direction_to(kTarget);
  ASSERT_TRUE(inst().position(dir).ok());
  auto a = inst().angles();
  ASSERT_TRUE(a.ok()) << a.message();
  EXPECT_NEAR(a->hz, dir.hz, 1e-12);
  auto m = inst().measure();
  ASSERT_TRUE(m.ok()) << m.message();
  EXPECT_NEAR(m->slope_distance, std::sqrt(10.0 * 10 + 20 * 20 + 3 * 3), 1e-9);
  EXPECT_NEAR(m->v, dir.v, 1e-12);
  EXPECT_EQ(m->rc, 0);
  ASSERT_TRUE(inst().take_image().ok());
  EXPECT_EQ(dev_->images(), 1);
}

TEST_F(GeoComTest, MeasureWithoutTargetIsNoTarget) {
  ASSERT_TRUE(inst().position({M_PI, 1.0}).ok());
  auto m = inst().measure();
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.code(), InstrumentError::NoTarget);
  EXPECT_NE(m.message().find("TMC_ANGLE_OK"), std::string::npos) << m.message();
}

TEST_F(GeoComTest, SetAndGetStation) {
  const hal::instrument::StationSetup s{512345.678, 5012345.678, 431.25, 1.612};
  ASSERT_TRUE(inst().set_station(s).ok());
  auto g = inst().station();
  ASSERT_TRUE(g.ok()) << g.message();
  EXPECT_DOUBLE_EQ(g->e, s.e);
  EXPECT_DOUBLE_EQ(g->n, s.n);
  EXPECT_DOUBLE_EQ(g->h, s.h);
  EXPECT_DOUBLE_EQ(g->instrument_height, s.instrument_height);
}

TEST_F(GeoComTest, BusyThenOkIsRetried) {
  dev_->set_fault(GeoComFault::Busy, 1);
  auto a = inst().angles();
  ASSERT_TRUE(a.ok()) << a.message();
  EXPECT_EQ(dev_->requests(), 2);
}

TEST_F(GeoComTest, ComTimedOutIsRetried) {
  dev_->set_fault(GeoComFault::ComTimedOut, 1);
  ASSERT_TRUE(inst().ping().ok());
  dev_->set_fault(GeoComFault::ComTimedOut, 2);
  auto t = inst().ping();
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.code(), InstrumentError::Timeout);
  EXPECT_NE(t.message().find("GRC_COM_TIMEDOUT"), std::string::npos) << t.message();
}

TEST_F(GeoComTest, BusyBeyondTheRetriesIsBusy) {
  dev_->set_fault(GeoComFault::Busy, 5);
  auto a = inst().angles();
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.code(), InstrumentError::Busy);
  EXPECT_NE(a.message().find("TMC_BUSY"), std::string::npos) << a.message();
}

TEST_F(GeoComTest, SilenceIsATimeoutNamingTheDevice) {
  dev_->set_fault(GeoComFault::Silent, 5);
  auto t = inst().ping();
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.code(), InstrumentError::Timeout);
  EXPECT_NE(t.message().find(dev_->path()), std::string::npos) << t.message();
  EXPECT_NE(t.message().find("RPC 5008"), std::string::npos) << t.message();
  EXPECT_EQ(dev_->requests(), 2);  // one retry
}

TEST_F(GeoComTest, GarbageIsAParseErrorThenTheNextRequestWorks) {
  dev_->set_fault(GeoComFault::Garbage, 1);
  auto t = inst().ping();
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.code(), InstrumentError::Protocol);
  EXPECT_NE(t.message().find(dev_->path()), std::string::npos) << t.message();
  auto u = inst().ping();
  ASSERT_TRUE(u.ok()) << u.message();
}

TEST_F(GeoComTest, ReplyToAnotherTransactionIsRejected) {
  dev_->set_fault(GeoComFault::WrongTrid, 2);  // both attempts
  auto a = inst().angles();
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.code(), InstrumentError::WrongTransaction);
  EXPECT_EQ(inst().dropped_replies(), 2);
  EXPECT_NE(a.message().find("replies to other transactions dropped"), std::string::npos) << a.message();
  EXPECT_TRUE(inst().angles().ok());
}

// A reply with the right transaction id but another RPC's values (an instrument that lost
// track of its requests): a Protocol error naming the RPC, never the other reply's numbers.
TEST_F(GeoComTest, ReplyToAnotherRpcIsAProtocolError) {
  dev_->set_fault(GeoComFault::WrongRpc, 1);  // TMC_GetStation answered with the date/time
  auto st = inst().station();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code(), InstrumentError::Protocol) << st.message();
  EXPECT_NE(st.message().find("RPC 2009"), std::string::npos) << st.message();
  dev_->set_fault(GeoComFault::WrongRpc, 1);  // CSV_GetDateTime answered with the angles
  auto t = inst().ping();
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.code(), InstrumentError::Protocol) << t.message();
  EXPECT_NE(t.message().find("RPC 5008"), std::string::npos) << t.message();
  auto ok = inst().station();
  ASSERT_TRUE(ok.ok()) << ok.message();
  EXPECT_DOUBLE_EQ(ok->instrument_height, 1.5);
}

TEST_F(GeoComTest, LateReplyIsDroppedAndTheRetryAnswered) {
  dev_->set_fault(GeoComFault::Late, 1, 220ms);  // later than the 150 ms reply timeout
  auto a = inst().angles();
  ASSERT_TRUE(a.ok()) << a.message();
  EXPECT_EQ(inst().dropped_replies(), 1);  // the late reply to the first attempt
}

TEST_F(GeoComTest, CorruptedCrcIsRejected) {
  restart_with_crc();
  ASSERT_TRUE(inst().capabilities().checksum);
  ASSERT_TRUE(inst().ping().ok());  // CRC both ways
  dev_->set_fault(GeoComFault::BadCrc, 1);
  auto t = inst().ping();
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.code(), InstrumentError::BadCrc);
  EXPECT_TRUE(inst().ping().ok());
}

TEST_F(GeoComTest, DeviceVanishesAndReturns) {
  ASSERT_TRUE(inst().ping().ok());
  dev_->power_off();
  auto t = inst().ping();
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.code(), InstrumentError::Disconnected) << t.message();
  EXPECT_NE(t.message().find(dev_->path()), std::string::npos) << t.message();
  ASSERT_TRUE(dev_->power_on().ok());
  auto u = inst().ping();
  ASSERT_TRUE(u.ok()) << u.message();
  EXPECT_EQ(port_->reconnects(), 1);
}

TEST_F(GeoComTest, SimulatorAnswersGetAngle1AndBapRaw) {
  // The other RPCs of the simulated instrument, spoken raw through the port.
  hal::instrument::Angles dir = direction_to(kTarget);
  ASSERT_TRUE(inst().position(dir).ok());
  hal::geocom::codec::GeoComRequest req;
  hal::geocom::codec::GeoComParser parser;
  auto roundtrip = [&](std::string_view line) -> const hal::geocom::codec::GeoComFrame* {
    EXPECT_TRUE(port_->flush_input().ok());
    EXPECT_TRUE(port_->write_all({reinterpret_cast<const uint8_t*>(line.data()), line.size()}, 100ms).ok());
    uint8_t buf[64];
    for (int i = 0; i < 20; ++i) {
      auto n = port_->read(buf, 200ms);
      if (!n.ok()) return nullptr;
      for (size_t k = 0; k < *n; ++k)
        if (parser.feed(buf[k]) == core::protocol::FeedState::Complete) return &parser.frame();
    }
    return nullptr;
  };
  const auto* f = roundtrip(*req.begin(2003, 42).add_int(1).finish());
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->trid, 42);
  EXPECT_EQ(f->size(), 9u);
  EXPECT_NEAR(*f->double_at(0), dir.hz, 1e-12);
  f = roundtrip(*req.begin(17017, 43).add_int(2).finish());
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->rc, 0);
  EXPECT_NEAR(*f->double_at(2), std::sqrt(509.0), 1e-9);
  f = roundtrip(*req.begin(1234, 44).finish());
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->rc, 2);  // GRC_IVPARAM for an RPC the simulator does not know
}
