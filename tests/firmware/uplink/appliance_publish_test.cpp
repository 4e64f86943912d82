// The appliance on the simulated board publishes its epochs through a real mosquitto broker
// (mutual TLS, client certificates required): `rgbdmon-sim run --board sim` with [uplink] set,
// an independent mosquitto_sub receives the records, and every record decodes to exactly
// what the appliance stored in its database for that epoch (count, ids and dh of every
// point, in micrometres).
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "broker_fixture.hpp"
#include "tests/support/read_text.hpp"
#include "core/wire/geometry_codec.hpp"
#include "core/wire/record_codec.hpp"

namespace fs = std::filesystem;
using uplink_test::Broker;

namespace {

using rgbdmon_test::read_text;

// dh (um, rounded as the appliance encodes) of every stored result of an epoch, by feature id
std::map<uint32_t, int32_t> stored_dh(const fs::path& db, const std::string& epoch) {
  std::map<uint32_t, int32_t> out;
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) return out;
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(h, "SELECT feature_id, dh_mm FROM results WHERE epoch_id = ?", -1, &st, nullptr);
  sqlite3_bind_int64(st, 1, std::stoll(epoch));
  while (sqlite3_step(st) == SQLITE_ROW)
    out[uint32_t(sqlite3_column_int64(st, 0))] = int32_t(std::lround(sqlite3_column_double(st, 1) * 1000.0));
  sqlite3_finalize(st);
  sqlite3_close(h);
  return out;
}

}  // namespace

TEST(AppliancePublish, SimulatedBoardPublishesEveryEpochOverMutualTls) {
  if (auto why = Broker::missing_tools(); !why.empty()) GTEST_SKIP() << why;
  const std::string bin = std::string(RGBDMON_BINARY_DIR) + "/bin/rgbdmon-sim";
  if (std::system((bin + " --version >/dev/null 2>&1").c_str()) != 0)
    GTEST_SKIP() << bin << " does not run on this host (a cross build: its tests run under qemu, the binary does not)";
  const fs::path dir = fs::temp_directory_path() / ("rgbdmon-publish-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  Broker b;
  std::string err;
  ASSERT_TRUE(b.setup(dir.string(), err)) << err;
  ASSERT_TRUE(b.start());
  ASSERT_TRUE(b.start_subscriber());

  // the demo site file, with the uplink pointed at the test broker
  std::string conf = read_text(fs::path(RGBDMON_SOURCE_DIR) / "board/sim/demo.conf");
  conf = std::regex_replace(conf, std::regex("\\nid = [^\\n]*"), "\nid = rgbdmon-bridge-07");
  conf = std::regex_replace(conf, std::regex("\\[uplink\\][^\\[]*"),
                            "[uplink]\nhost = localhost\nport = " + std::to_string(b.tls_port) + "\nca = " +
                                b.pki("ca.crt") + "\ncert = " + b.pki("client.crt") + "\nkey = " +
                                b.pki("client.key") + "\nwindow = 00:00-24:00\n\n");
  const fs::path site = dir / "site.conf";
  std::ofstream(site) << conf;
  const fs::path data = dir / "data";
  const std::string cmd = bin + " run --board sim --config " +
                          site.string() + " --data " + data.string() + " --epochs 3 --loads 0,3,6 >" +
                          (dir / "run.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(dir / "run.log");

  // wait for the records of epochs 2 and 3 (a summary and a points record each; the alarm of
  // epoch 3 comes as well, so counting distinct messages is not enough: the run's last points
  // record can still be on its way from the broker to the subscriber when the count is reached)
  std::vector<uplink_test::Message> got;
  for (int i = 0; i < 500; ++i) {
    got = b.received();
    std::set<std::string> have;
    for (const auto& m : got) {
      auto kind = core::wire::peek_kind(m.payload);
      if (!kind.ok()) continue;
      if (*kind == core::wire::RecordKind::Summary) {
        core::wire::EpochSummary s;
        if (core::wire::decode_summary(m.payload, s).ok()) have.insert("s" + s.epoch_id);
      } else if (*kind == core::wire::RecordKind::Points) {
        core::wire::PointsHeader h;
        core::BoundedVector<core::wire::RecordPoint> pts(100000);
        if (core::wire::decode_points(m.payload, h, pts).ok()) have.insert("p" + h.epoch_id);
      }
    }
    if (have.count("s2") && have.count("s3") && have.count("p2") && have.count("p3")) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::map<std::string, core::wire::EpochSummary> summaries;
  std::map<std::string, std::map<uint32_t, int32_t>> points;
  int geometry_records = 0;
  for (const auto& m : got) {
    ASSERT_EQ(m.topic.rfind("rgbdmon/rgbdmon-bridge-07/", 0), 0u) << m.topic;
    auto kind = core::wire::peek_kind(m.payload);
    ASSERT_TRUE(kind.ok()) << kind.message();
    if (*kind == core::wire::RecordKind::Geometry) {  // rgbdmon/1.1: when epoch 1 became the reference
      EXPECT_EQ(m.topic, "rgbdmon/rgbdmon-bridge-07/geometry");
      core::wire::GeometryHeader g;
      core::BoundedVector<core::wire::ReferencePoint> ref(100000);
      std::span<const uint8_t> thumb;
      auto st = core::wire::decode_geometry(m.payload, g, ref, thumb);
      ASSERT_TRUE(st.ok()) << st.message();
      EXPECT_EQ(g.epoch_id, "1");
      EXPECT_GT(ref.size(), 1000u);
      EXPECT_GT(thumb.size(), 1000u);
      EXPECT_LE(thumb.size(), 30000u);
      std::printf("geometry record: %zu points, thumbnail %zu bytes, %zu bytes in all (%.2f bytes/point without it)\n",
                  ref.size(), thumb.size(), m.payload.size(), double(m.payload.size() - thumb.size()) / ref.size());
      ++geometry_records;
      continue;
    }
    if (*kind == core::wire::RecordKind::Summary) {
      core::wire::EpochSummary s;
      ASSERT_TRUE(core::wire::decode_summary(m.payload, s).ok());
      summaries[s.epoch_id] = s;
    } else {
      core::wire::PointsHeader h;
      core::BoundedVector<core::wire::RecordPoint> pts(100000);
      ASSERT_TRUE(core::wire::decode_points(m.payload, h, pts).ok());
      auto& map = points[h.epoch_id];
      for (const auto& p : pts) map[p.id] = p.dh_um;
    }
  }
  EXPECT_EQ(geometry_records, 1);
  const fs::path db = data / "rgbdmon.db";
  std::string arrived;
  for (const auto& m : got) arrived += m.topic + " (" + std::to_string(m.payload.size()) + " B)\n";
  for (const char* epoch : {"2", "3"}) {
    ASSERT_TRUE(summaries.count(epoch)) << "no summary of epoch " << epoch << "\n" << read_text(dir / "run.log");
    ASSERT_TRUE(points.count(epoch)) << "no points of epoch " << epoch << "; arrived:\n" << arrived
                                     << read_text(dir / "run.log");
    const auto want = stored_dh(db, epoch);
    EXPECT_GT(want.size(), 1000u);
    EXPECT_EQ(summaries[epoch].dh.count, want.size());
    EXPECT_EQ(points[epoch], want) << "epoch " << epoch << ": the points record differs from the stored results";
  }
  // nothing left in the outbox: every record was acknowledged
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(h, "SELECT count(*) FROM outbox", -1, &st, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), 0);
  sqlite3_finalize(st);
  sqlite3_close(h);
  fs::remove_all(dir);
}
