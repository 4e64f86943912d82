// The uplink end to end: Outbox (SQLite) + Uplink + MqttSession + MbedtlsChannel against a
// real mosquitto broker with mutual TLS; an independent mosquitto_sub must receive every
// record byte-identical to what was stored. Link faults (broker stopped mid-backlog and
// restarted, broker frozen during a publish) and security refusals (foreign CA, wrong host
// name, expired certificate, plaintext port, a key file readable by others).
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "broker_fixture.hpp"
#include "core/common/strings.hpp"
#include "core/wire/geometry_codec.hpp"
#include "core/wire/record_codec.hpp"
#include "firmware/uplink/uplink.hpp"
#include "hal/tls/mbedtls_channel.hpp"

using namespace firmware::uplink;
using namespace core::wire;
using uplink_test::Broker;
using uplink_test::Message;

namespace {

int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string record_id_of(const std::vector<uint8_t>& payload) {
  auto kind = peek_kind(payload);
  if (!kind) return "undecodable: " + kind.message();
  if (*kind == RecordKind::Summary) {
    EpochSummary s;
    if (auto st = decode_summary(payload, s); !st) return "undecodable: " + st.message();
    return record_id(s.appliance_id, s.epoch_id, *kind);
  }
  core::BoundedVector<RecordPoint> pts(20000);
  PointsHeader h;
  if (auto st = decode_points(payload, h, pts); !st) return "undecodable: " + st.message();
  return record_id(h.appliance_id, h.epoch_id, *kind);
}

void make_epoch(const std::string& appliance, int epoch, AlarmState alarm, size_t n, EpochSummary& s,
                std::vector<RecordPoint>& pts) {
  s = EpochSummary{};
  s.appliance_id = appliance;
  s.epoch_id = std::to_string(epoch);
  s.time_s = 1654078920 + 3600 * epoch;
  s.reference_epoch = "0";
  s.station_check = StationCheck::Ok;
  s.station_residual_um = 700 + epoch;
  s.lvdt_count = 2;
  s.lvdt[0] = {"LVDT1", 3841 + 10 * epoch};
  s.lvdt[1] = {"LVDT2", -1207 - epoch};
  s.dh = {static_cast<uint32_t>(n), -4210 * epoch, 1830, -9876 * epoch, 420};
  s.significant = static_cast<uint32_t>(n / 3);
  s.alarm = alarm;
  s.software_version = "0.1.0";
  pts.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const int k = static_cast<int>(i);
    pts[i] = {static_cast<uint32_t>(100 + 3 * i), (k * 37) % 2400 - 1200, (k * 53) % 2000 - 1000,
              -(k * 71 + 997 * epoch) % 14000, static_cast<uint32_t>(400 + (k * 13) % 1500)};
  }
}

// What the outbox holds: record_id -> payload.
std::map<std::string, std::vector<uint8_t>> stored(const std::string& db_path) {
  std::map<std::string, std::vector<uint8_t>> m;
  sqlite3* db = nullptr;
  sqlite3_open(db_path.c_str(), &db);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "SELECT record_id, payload FROM outbox", -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW) {
    const auto* b = static_cast<const uint8_t*>(sqlite3_column_blob(s, 1));
    m[reinterpret_cast<const char*>(sqlite3_column_text(s, 0))] = {b, b + sqlite3_column_bytes(s, 1)};
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return m;
}

// One appliance: its channel, outbox, session and uplink, wired as the firmware does.
struct Appliance {
  hal::tls::MbedtlsChannel channel;
  Outbox outbox;
  MqttSession session;
  Uplink uplink;
  std::string db;

  static SessionConfig session_config(const std::string& id, int port) {
    SessionConfig c;
    c.appliance_id = id;
    c.host = "127.0.0.1";
    c.port = static_cast<uint16_t>(port);
    c.keep_alive_s = 30;
    c.connect_timeout_ms = 2000;
    c.ack_timeout_ms = 2000;
    c.max_packet_bytes = 256 * 1024;
    return c;
  }
  static UplinkConfig fast() {
    UplinkConfig u;
    u.backoff_base_ms = 100;
    u.backoff_max_ms = 400;
    u.max_points = 5000;
    return u;
  }
  Appliance(const Broker& b, const std::string& id, int port, SessionConfig sc, UplinkConfig uc = fast())
      : session(channel, std::move(sc)), uplink(outbox, session, uc), db(b.file((id + ".db").c_str())) {
    (void)port;
  }
  Appliance(const Broker& b, const std::string& id, int port) : Appliance(b, id, port, session_config(id, port)) {}

  core::Status<hal::tls::TlsError> configure(const Broker& b, const std::string& server_name = "localhost",
                                             const std::string& key_path = "") {
    return channel.configure({b.pki("ca.crt"), b.pki("client.crt"), key_path.empty() ? b.pki("client.key") : key_path, server_name});
  }
  bool open() { return outbox.open(db).ok(); }
  void submit(int epoch, AlarmState alarm, size_t n) {
    EpochSummary s;
    std::vector<RecordPoint> p;
    make_epoch(session.config().appliance_id, epoch, alarm, n, s, p);
    auto st = uplink.submit(s, p, now_ms());
    ASSERT_TRUE(st.ok()) << st.message();
  }
  int64_t pending() { return *outbox.pending(); }
  // Services until the outbox is empty (real clock, so backoff deadlines pass).
  bool drain(int timeout_ms) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < end) {
      (void)uplink.service(now_ms());
      if (pending() == 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
};

std::vector<Message> received_for(const Broker& b, const std::string& appliance) {
  std::vector<Message> out;
  for (auto& m : b.received())
    if (m.topic.rfind("rgbdmon/" + appliance + "/", 0) == 0) out.push_back(std::move(m));
  return out;
}

// Waits until `n` distinct records of the appliance arrived; returns them in order.
std::vector<Message> wait_for(const Broker& b, const std::string& appliance, size_t n, int timeout_ms = 5000) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    auto got = received_for(b, appliance);
    std::set<std::vector<uint8_t>> distinct;
    for (const auto& m : got) distinct.insert(m.payload);
    if (distinct.size() >= n || std::chrono::steady_clock::now() > end) return got;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// Every received record equals the stored bytes of its id; returns the ids in order of
// first arrival and counts duplicates.
std::vector<std::string> check_identical(const std::vector<Message>& got,
                                         const std::map<std::string, std::vector<uint8_t>>& want, int* dups) {
  std::vector<std::string> order;
  std::set<std::string> seen;
  *dups = 0;
  for (const auto& m : got) {
    const std::string id = record_id_of(m.payload);
    auto it = want.find(id);
    EXPECT_NE(it, want.end()) << "unexpected record " << id;
    if (it != want.end()) {
      EXPECT_EQ(m.payload, it->second) << id << " differs from the stored bytes";
    }
    if (seen.insert(id).second)
      order.push_back(id);
    else
      ++*dups;
  }
  return order;
}

}  // namespace

class UplinkBroker : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    missing_ = Broker::missing_tools();
    if (!missing_.empty()) return;
    broker_ = new Broker;
    const std::string dir = std::string(RGBDMON_BINARY_DIR) + "/tests/uplink-broker-" + std::to_string(::getpid());
    ok_ = broker_->setup(dir, error_);
    if (ok_ && !(ok_ = broker_->start())) error_ = "mosquitto did not start; see " + broker_->file("broker.out");
    if (ok_ && !(ok_ = broker_->start_subscriber())) error_ = "mosquitto_sub did not start; see " + broker_->file("sub.out");
  }
  static void TearDownTestSuite() {
    const std::string dir = broker_ ? broker_->dir() : "";
    const bool passed = !::testing::Test::HasFailure();
    delete broker_;
    if (passed && !dir.empty()) std::system(("rm -rf '" + dir + "'").c_str());  // kept for a look when failing
    broker_ = nullptr;
  }
  void SetUp() override {
    if (!missing_.empty()) GTEST_SKIP() << "not installed: " << missing_ << " (scripts/setup installs them)";
    ASSERT_TRUE(ok_) << error_;
  }
  Broker& b() { return *broker_; }

  static inline Broker* broker_ = nullptr;
  static inline std::string missing_, error_;
  static inline bool ok_ = false;
};

TEST_F(UplinkBroker, DeliversEveryRecordByteIdentical) {
  Appliance a(b(), "bridge-07", b().tls_port);
  ASSERT_TRUE(a.configure(b()).ok());
  ASSERT_TRUE(a.open());
  // Nothing to send: the link stays down.
  ASSERT_TRUE(a.uplink.service(now_ms()).ok());
  EXPECT_EQ(a.channel.wire_bytes_sent(), 0u);
  for (int e = 1; e <= 3; ++e) a.submit(e, e == 2 ? AlarmState::Watch : AlarmState::None, 3000);
  const auto want = stored(a.db);
  ASSERT_EQ(want.size(), 6u);
  auto st = a.uplink.service(now_ms());
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(a.pending(), 0);
  EXPECT_FALSE(a.session.connected());  // empty outbox: link down again
  const auto got = wait_for(b(), "bridge-07", 6);
  int dups = 0;
  const auto order = check_identical(got, want, &dups);
  EXPECT_EQ(order, (std::vector<std::string>{"bridge-07/1/summary", "bridge-07/1/points", "bridge-07/2/summary",
                                             "bridge-07/2/points", "bridge-07/3/summary", "bridge-07/3/points"}));
  EXPECT_EQ(dups, 0);
  for (const auto& m : got) EXPECT_EQ(m.topic, "rgbdmon/bridge-07/epoch");
}

namespace {
std::vector<std::string> lines_of(const std::string& path) {
  std::vector<std::string> v;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}
}  // namespace

TEST_F(UplinkBroker, OfficeReceiverDecodesSubscriberOutputToCsv) {
  Appliance a(b(), "office-1", b().tls_port);
  ASSERT_TRUE(a.configure(b()).ok());
  ASSERT_TRUE(a.open());
  a.submit(5, AlarmState::Alarm, 4);
  ASSERT_TRUE(a.uplink.service(now_ms()).ok());
  ASSERT_EQ(wait_for(b(), "office-1", 2).size(), 2u);
  // scripts/receive decodes what the independent subscriber printed (python3-cbor2).
  const std::string out = b().file("office");
  const std::string cmd = std::string("/usr/bin/python3 '") + RGBDMON_SOURCE_DIR + "/scripts/receive' --from '" +
                          b().file("sub.out") + "' --out '" + out + "' 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;  // again: duplicates are dropped
  const auto summary = lines_of(out + "/office-1.csv");
  ASSERT_EQ(summary.size(), 2u);
  EXPECT_EQ(summary[0].rfind("record_id,epoch,time,reference,station_check", 0), 0u) << summary[0];
  EXPECT_EQ(summary[1],
            "office-1/5/summary,5,2022-06-01T15:22:00Z,0,ok,0.705,LVDT1=3.891;LVDT2=-1.212,4,-21.050,1.830,-49.380,"
            "0.420,1,alarm,0.1.0,rgbdmon/office-1/alarm");
  const auto points = lines_of(out + "/office-1-points.csv");
  ASSERT_EQ(points.size(), 5u);
  EXPECT_EQ(points[0], "record_id,epoch,reference,id,dx_mm,dy_mm,dh_mm,sigma_dh_mm");
  EXPECT_EQ(points[2], "office-1/5/points,5,0,103,-1.163,-0.947,-5.056,0.413");
}

TEST_F(UplinkBroker, WireBytesPerEpoch) {
  Appliance a(b(), "meter-01", b().tls_port);
  ASSERT_TRUE(a.configure(b()).ok());
  ASSERT_TRUE(a.open());
  // Session alone: TLS handshake, CONNECT/CONNACK, "online", "offline", DISCONNECT.
  ASSERT_TRUE(a.session.connect().ok());
  a.session.disconnect();
  const uint64_t session_bytes = a.channel.wire_bytes_sent() + a.channel.wire_bytes_received();
  a.submit(1, AlarmState::None, 3000);
  const auto want = stored(a.db);
  const size_t summary = want.at("meter-01/1/summary").size(), points = want.at("meter-01/1/points").size();
  const uint64_t s0 = a.channel.wire_bytes_sent(), r0 = a.channel.wire_bytes_received();
  ASSERT_TRUE(a.uplink.service(now_ms()).ok());
  const uint64_t sent = a.channel.wire_bytes_sent() - s0, recv = a.channel.wire_bytes_received() - r0;
  std::printf("records: summary %zu B, points %zu B for 3000 points (%.2f B/point)\n", summary, points, points / 3000.0);
  std::printf("wire, one epoch wake (TLS included): %llu B sent + %llu B received; of which session set-up/tear-down "
              "%llu B; epoch payload %zu B\n",
              static_cast<unsigned long long>(sent), static_cast<unsigned long long>(recv),
              static_cast<unsigned long long>(session_bytes), summary + points);
  EXPECT_LE(summary, 200u);
  EXPECT_LE(points, 16u * 3000);
  EXPECT_GT(sent, summary + points);
  EXPECT_LT(sent, summary + points + session_bytes + 2048);
  int dups = 0;
  check_identical(wait_for(b(), "meter-01", 2), want, &dups);
}

TEST_F(UplinkBroker, BrokerStoppedMidBacklogAlarmsFirstThenOldest) {
  Appliance a(b(), "bridge-08", b().tls_port);
  ASSERT_TRUE(a.configure(b()).ok());
  ASSERT_TRUE(a.open());
  for (int e = 1; e <= 6; ++e) a.submit(e, e == 4 ? AlarmState::Alarm : AlarmState::None, 200);
  auto st = a.uplink.service(now_ms(), 5);  // part of the backlog
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(a.pending(), 7);
  b().stop();
  a.submit(7, AlarmState::Alarm, 200);  // a new alarm during the outage
  auto want = stored(a.db);
  st = a.uplink.service(now_ms());
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("retry in"), std::string::npos) << st.message();
  EXPECT_EQ(a.pending(), 9);  // nothing lost
  ASSERT_TRUE(b().start());
  if (!b().subscriber_running()) {
    ASSERT_TRUE(b().start_subscriber());
  }
  ASSERT_TRUE(a.drain(10000));
  // The five sent before the outage were stored too.
  for (const char* id : {"bridge-08/4/summary", "bridge-08/1/summary", "bridge-08/1/points", "bridge-08/2/summary",
                         "bridge-08/2/points"}) {
    EpochSummary s;
    std::vector<RecordPoint> p;
    const int e = id[10] - '0';
    make_epoch("bridge-08", e, e == 4 ? AlarmState::Alarm : AlarmState::None, 200, s, p);
    std::vector<uint8_t> buf(16384);
    const bool summary = std::string(id).find("summary") != std::string::npos;
    const size_t n = summary ? *encode_summary(s, buf) : *encode_points({s.appliance_id, s.epoch_id, s.reference_epoch}, p, buf);
    buf.resize(n);
    want[id] = buf;
  }
  const auto got = wait_for(b(), "bridge-08", 14, 8000);
  int dups = 0;
  const auto order = check_identical(got, want, &dups);
  const std::vector<std::string> expected = {
      "bridge-08/4/summary", "bridge-08/1/summary", "bridge-08/1/points", "bridge-08/2/summary", "bridge-08/2/points",
      "bridge-08/7/summary", "bridge-08/3/summary", "bridge-08/3/points", "bridge-08/4/points", "bridge-08/5/summary",
      "bridge-08/5/points",  "bridge-08/6/summary", "bridge-08/6/points", "bridge-08/7/points"};
  EXPECT_EQ(order, expected);
  std::printf("broker restart: %zu messages, %d duplicates (same record id, same bytes)\n", got.size(), dups);
  for (const auto& m : got)
    EXPECT_EQ(m.topic, record_id_of(m.payload).find("summary") != std::string::npos &&
                               (record_id_of(m.payload)[10] == '4' || record_id_of(m.payload)[10] == '7')
                           ? "rgbdmon/bridge-08/alarm"
                           : "rgbdmon/bridge-08/epoch");
}

TEST_F(UplinkBroker, ConnectionLostDuringPublishIsRetried) {
  SessionConfig sc = Appliance::session_config("bridge-09", b().tls_port);
  sc.ack_timeout_ms = 400;
  Appliance a(b(), "bridge-09", b().tls_port, sc);
  ASSERT_TRUE(a.configure(b()).ok());
  ASSERT_TRUE(a.open());
  for (int e = 1; e <= 2; ++e) a.submit(e, AlarmState::None, 100);
  const auto want = stored(a.db);
  ASSERT_TRUE(a.uplink.service(now_ms(), 1).ok());
  EXPECT_TRUE(a.session.connected());  // backlog left: the link stays up
  b().pause();  // the broker stops answering in the middle of the next publish
  auto st = a.uplink.service(now_ms(), 1);
  b().resume();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code(), UplinkError::Timeout) << st.message();
  EXPECT_NE(st.message().find("no PUBACK within 400 ms"), std::string::npos) << st.message();
  EXPECT_EQ(a.pending(), 3);  // the unacknowledged record stays
  ASSERT_TRUE(a.drain(10000));
  const auto got = wait_for(b(), "bridge-09", 4);
  int dups = 0;
  const auto order = check_identical(got, want, &dups);
  EXPECT_EQ(order, (std::vector<std::string>{"bridge-09/1/summary", "bridge-09/1/points", "bridge-09/2/summary",
                                             "bridge-09/2/points"}));
  std::printf("publish cut: %zu messages, %d duplicates (same record id, same bytes)\n", got.size(), dups);
}

TEST_F(UplinkBroker, UntrustedServersAreRefusedAndNothingIsSent) {
  struct Case {
    const char* id;
    int port;
    const char* server_name;
    const char* expect;
  };
  const Case cases[] = {
      {"sec-ca", b().other_ca_port, "localhost", "not correctly signed by the trusted CA"},
      {"sec-name", b().tls_port, "wrong.example", "does not match with the expected CN"},
      {"sec-expired", b().expired_port, "localhost", "validity has expired"},
      {"sec-plain", b().plain_port, "localhost", "is the server speaking TLS on this port?"},
  };
  for (const auto& c : cases) {
    Appliance a(b(), c.id, c.port);
    ASSERT_TRUE(a.configure(b(), c.server_name).ok());
    ASSERT_TRUE(a.open());
    a.submit(1, AlarmState::Alarm, 10);
    auto st = a.uplink.service(now_ms());
    ASSERT_FALSE(st.ok()) << c.id;
    EXPECT_EQ(st.code(), UplinkError::Link) << st.message();
    EXPECT_NE(st.message().find(c.expect), std::string::npos) << c.id << ": " << st.message();
    EXPECT_NE(st.message().find("127.0.0.1:" + std::to_string(c.port)), std::string::npos) << st.message();
    EXPECT_EQ(a.pending(), 2) << c.id;
    std::printf("%s: %s\n", c.id, st.message().c_str());
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  for (const auto& m : b().received()) EXPECT_EQ(m.topic.rfind("rgbdmon/sec-", 0), std::string::npos) << m.topic;
}

TEST_F(UplinkBroker, KeyFileReadableByOthersIsRefused) {
  const std::string loose = b().file("loose.key");
  std::ifstream in(b().pki("client.key"));
  std::string key((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(loose) << key;
  ::chmod(loose.c_str(), 0644);
  hal::tls::MbedtlsChannel ch;
  auto st = ch.configure({b().pki("ca.crt"), b().pki("client.crt"), loose, "localhost"});
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code(), hal::tls::TlsError::KeyPermissions);
  EXPECT_NE(st.message().find(loose), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("0644"), std::string::npos) << st.message();
  // Never key material in messages.
  const std::string body = key.substr(key.find('\n') + 1, 20);
  EXPECT_EQ(st.message().find(body), std::string::npos);
  EXPECT_EQ(st.message().find("PRIVATE KEY"), std::string::npos);
}

TEST_F(UplinkBroker, LingerWindowAndKeepAlive) {
  SessionConfig sc = Appliance::session_config("bridge-10", b().tls_port);
  sc.keep_alive_s = 1;
  UplinkConfig uc = Appliance::fast();
  uc.linger_ms = 5000;
  Appliance a(b(), "bridge-10", b().tls_port, sc, uc);
  ASSERT_TRUE(a.configure(b()).ok());
  ASSERT_TRUE(a.open());
  a.submit(1, AlarmState::None, 0);  // a summary only
  const int64_t t = now_ms();
  ASSERT_TRUE(a.uplink.service(t).ok());
  EXPECT_EQ(a.pending(), 0);
  EXPECT_TRUE(a.session.connected());  // within the linger window
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // idle for over half the keep-alive
  const uint64_t before = a.channel.wire_bytes_received();
  auto st = a.uplink.service(t + 1000);  // PINGREQ / PINGRESP
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_TRUE(a.session.connected());
  EXPECT_GT(a.channel.wire_bytes_received(), before);  // the PINGRESP arrived
  ASSERT_TRUE(a.uplink.service(t + 5000).ok());
  EXPECT_FALSE(a.session.connected());  // window over: link down
  EXPECT_EQ(wait_for(b(), "bridge-10", 1).size(), 1u);
}

TEST_F(UplinkBroker, TransmitWindowHoldsEpochsButNotAlarms) {
  UplinkConfig uc = Appliance::fast();
  uc.window_start_min = 22 * 60;  // 22:00-04:00 UTC, across midnight
  uc.window_end_min = 4 * 60;
  Appliance a(b(), "bridge-11", b().tls_port, Appliance::session_config("bridge-11", b().tls_port), uc);
  ASSERT_TRUE(a.configure(b()).ok());
  ASSERT_TRUE(a.open());
  const int64_t day = 1654041600000;  // 2022-06-01T00:00:00Z
  const int64_t noon = day + 12 * 3600000;
  EXPECT_FALSE(a.uplink.in_window(noon));
  EXPECT_TRUE(a.uplink.in_window(day + 23 * 3600000));
  EXPECT_TRUE(a.uplink.in_window(day + 3 * 3600000));
  EXPECT_FALSE(a.uplink.in_window(day + 4 * 3600000));
  EpochSummary s;
  std::vector<RecordPoint> p;
  make_epoch("bridge-11", 1, AlarmState::None, 5, s, p);
  ASSERT_TRUE(a.uplink.submit(s, p, noon).ok());
  auto want = stored(a.db);
  ASSERT_TRUE(a.uplink.service(noon).ok());  // outside the window, nothing urgent: link stays down
  EXPECT_EQ(a.channel.wire_bytes_sent(), 0u);
  make_epoch("bridge-11", 2, AlarmState::Alarm, 5, s, p);
  ASSERT_TRUE(a.uplink.submit(s, p, noon + 1000).ok());
  want.merge(stored(a.db));
  ASSERT_EQ(want.size(), 4u);
  ASSERT_TRUE(a.uplink.service(noon + 1000).ok());  // the alarm goes at once
  EXPECT_EQ(a.pending(), 3);
  EXPECT_FALSE(a.session.connected());  // and the link goes down again
  ASSERT_TRUE(a.uplink.service(day + 23 * 3600000).ok());  // in the window: the rest
  EXPECT_EQ(a.pending(), 0);
  const auto got = wait_for(b(), "bridge-11", 4);
  int dups = 0;
  const auto order = check_identical(got, want, &dups);
  EXPECT_EQ(order, (std::vector<std::string>{"bridge-11/2/summary", "bridge-11/1/summary", "bridge-11/1/points",
                                             "bridge-11/2/points"}));
}

// rgbdmon/1.1: the reference geometry goes once when submitted, and again when the office
// asks on rgbdmon/<id>/cmd (a retained command, read by the session after its SUBSCRIBE);
// the same request number, delivered again with every later session, is answered once.
TEST_F(UplinkBroker, GeometryIsSentAgainOnTheOfficesRequestOnce) {
  Appliance a(b(), "geo-01", b().tls_port);
  ASSERT_TRUE(a.configure(b()).ok());
  ASSERT_TRUE(a.open());
  GeometryHeader h{"geo-01", "1", 2592, 1944};
  std::vector<ReferencePoint> pts(500);
  for (size_t i = 0; i < pts.size(); ++i)
    pts[i] = {uint32_t(10 + 2 * i), 5123456780 + int64_t(i) * 120, 50987654321, 1234567 + int64_t(i % 7),
              int32_t(1000 + 40 * i), 9000};
  const std::vector<uint8_t> jpeg(2000, 0x5A);
  ASSERT_TRUE(a.uplink.submit_geometry(h, pts, jpeg, now_ms(), true).ok());
  ASSERT_TRUE(a.uplink.service(now_ms()).ok());
  const auto geometry_count = [&] {
    size_t n = 0;
    for (const auto& m : received_for(b(), "geo-01")) n += m.topic == "rgbdmon/geo-01/geometry";
    return n;
  };
  const auto wait_geometry = [&](size_t n) {
    for (int i = 0; i < 250 && geometry_count() < n; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return geometry_count();
  };
  ASSERT_EQ(wait_geometry(1), 1u);
  // what arrived is the geometry, decodable and equal
  for (const auto& m : received_for(b(), "geo-01"))
    if (m.topic == "rgbdmon/geo-01/geometry") {
      GeometryHeader d;
      core::BoundedVector<ReferencePoint> dp(1000);
      std::span<const uint8_t> thumb;
      ASSERT_TRUE(decode_geometry(m.payload, d, dp, thumb).ok());
      EXPECT_EQ(dp.size(), pts.size());
      EXPECT_EQ(thumb.size(), jpeg.size());
    }
  // the office asks (retained, so an appliance whose link is down gets it on its next session)
  std::vector<uint8_t> cmd(128);
  auto n = encode_command({"geo-01", "now", CommandCode::SendGeometry, 42}, cmd);
  ASSERT_TRUE(n.ok());
  std::string hex;
  for (size_t i = 0; i < *n; ++i) hex += core::strprintf("\\%03o", cmd[i]);  // octal: /bin/sh is dash
  const std::string pub = "printf '" + hex + "' | mosquitto_pub -h 127.0.0.1 -p " + std::to_string(b().tls_port) +
                          " --cafile " + b().pki("ca.crt") + " --cert " + b().pki("client.crt") + " --key " +
                          b().pki("client.key") + " -q 1 -r -t rgbdmon/geo-01/cmd -s";
  ASSERT_EQ(std::system(pub.c_str()), 0) << pub;
  a.submit(2, AlarmState::None, 10);  // an epoch brings the link up
  ASSERT_TRUE(a.uplink.service(now_ms()).ok());
  EXPECT_EQ(a.uplink.geometry_requests(), 1);
  EXPECT_EQ(a.pending(), 0);
  EXPECT_EQ(wait_geometry(2), 2u);
  // the next session sees the same retained request: not answered again
  a.submit(3, AlarmState::None, 10);
  ASSERT_TRUE(a.uplink.service(now_ms()).ok());
  EXPECT_EQ(a.uplink.geometry_requests(), 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(geometry_count(), 2u);
  EXPECT_TRUE(a.uplink.last_command_error().empty()) << a.uplink.last_command_error();
  std::system(("mosquitto_pub -h 127.0.0.1 -p " + std::to_string(b().tls_port) + " --cafile " + b().pki("ca.crt") +
               " --cert " + b().pki("client.crt") + " --key " + b().pki("client.key") +
               " -q 1 -r -n -t rgbdmon/geo-01/cmd").c_str());
}
