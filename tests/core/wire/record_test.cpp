// rgbdmon/1 records: budgets, round trip, strict decoding, and interoperability with two
// independent CBOR decoders: Debian's libcbor (linked by this test only) and python3-cbor2.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/wire/cbor_writer.hpp"
#include "core/wire/record_codec.hpp"
#include "python_helpers.hpp"

#ifdef RGBDMON_HAVE_LIBCBOR
#include <cbor.h>
#endif

using namespace core::wire;
using wire_test::have_cbor2;
using wire_test::run;
using wire_test::tmp_file;

namespace {

EpochSummary sample_summary() {
  EpochSummary s;
  s.appliance_id = "bridge-07";
  s.epoch_id = "214";
  s.time_s = 1654078920;  // 2022-06-01T10:22:00Z
  s.reference_epoch = "200";
  s.station_check = StationCheck::Ok;
  s.station_residual_um = 812;
  s.lvdt_count = 2;
  s.lvdt[0] = {"LVDT1", 3841};
  s.lvdt[1] = {"LVDT2", -1207};
  s.dh = {3000, -4210, 1830, -9876, 420};
  s.significant = 1234;
  s.alarm = AlarmState::Watch;
  s.software_version = "0.1.0";
  return s;
}

// A beam-like field: ids with gaps, displacements of a few millimetres.
std::vector<RecordPoint> sample_points(size_t n) {
  std::vector<RecordPoint> p(n);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> gap(1, 4), lat(-2500, 2500), vert(-15000, 800), sig(300, 2500);
  uint32_t id = 17;
  for (auto& q : p) {
    q.id = id;
    id += static_cast<uint32_t>(gap(rng));
    q.dx_um = lat(rng), q.dy_um = lat(rng), q.dh_um = vert(rng);
    q.sigma_dh_um = static_cast<uint32_t>(sig(rng));
  }
  return p;
}

std::vector<uint8_t> encoded_summary(const EpochSummary& s) {
  std::vector<uint8_t> buf(256);
  auto n = encode_summary(s, buf);
  EXPECT_TRUE(n.ok()) << (n.ok() ? "" : n.message());
  buf.resize(n.ok() ? *n : 0);
  return buf;
}

std::vector<uint8_t> encoded_points(const std::vector<RecordPoint>& p) {
  std::vector<uint8_t> buf(64 + 24 * p.size());
  auto n = encode_points({"bridge-07", "214", "200"}, p, buf);
  EXPECT_TRUE(n.ok()) << (n.ok() ? "" : n.message());
  buf.resize(n.ok() ? *n : 0);
  return buf;
}

}  // namespace

TEST(Record, SummaryRoundTripWithinBudget) {
  const auto s = sample_summary();
  const auto bytes = encoded_summary(s);
  std::printf("summary record: %zu bytes\n", bytes.size());
  EXPECT_LE(bytes.size(), 200u);
  EpochSummary d;
  ASSERT_TRUE(decode_summary(bytes, d).ok());
  EXPECT_EQ(d.appliance_id, s.appliance_id);
  EXPECT_EQ(d.epoch_id, s.epoch_id);
  EXPECT_EQ(d.time_s, s.time_s);
  EXPECT_EQ(d.reference_epoch, s.reference_epoch);
  EXPECT_EQ(d.station_check, s.station_check);
  EXPECT_EQ(d.station_residual_um, s.station_residual_um);
  ASSERT_EQ(d.lvdt_count, 2);
  EXPECT_EQ(d.lvdt[1].id, "LVDT2");
  EXPECT_EQ(d.lvdt[1].reading_um, -1207);
  EXPECT_EQ(d.dh.count, 3000u);
  EXPECT_EQ(d.dh.min_um, -9876);
  EXPECT_EQ(d.dh.max_um, 420);
  EXPECT_EQ(d.significant, 1234u);
  EXPECT_EQ(d.alarm, AlarmState::Watch);
  EXPECT_EQ(d.software_version, "0.1.0");
  EXPECT_EQ(*peek_kind(bytes), RecordKind::Summary);
  // A full summary (8 LVDTs with long ids, long strings) still fits the budget.
  auto big = s;
  big.appliance_id = "bridge-0007-n";
  big.lvdt_count = 8;
  for (auto& l : big.lvdt) l = {"LVDT8", -123456};
  EXPECT_LE(encoded_summary(big).size(), 200u);
}

TEST(Record, PointsRoundTripWithinBudget) {
  const auto pts = sample_points(3000);
  const auto bytes = encoded_points(pts);
  const double per_point = static_cast<double>(bytes.size()) / 3000.0;
  std::printf("points record, 3000 points: %zu bytes = %.2f bytes/point\n", bytes.size(), per_point);
  EXPECT_LE(per_point, 16.0);
  core::BoundedVector<RecordPoint> d(3000);
  PointsHeader h;
  ASSERT_TRUE(decode_points(bytes, h, d).ok());
  EXPECT_EQ(h.epoch_id, "214");
  EXPECT_EQ(h.reference_epoch, "200");
  ASSERT_EQ(d.size(), pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(d[i].id, pts[i].id);
    EXPECT_EQ(d[i].dx_um, pts[i].dx_um);
    EXPECT_EQ(d[i].dy_um, pts[i].dy_um);
    EXPECT_EQ(d[i].dh_um, pts[i].dh_um);
    EXPECT_EQ(d[i].sigma_dh_um, pts[i].sigma_dh_um);
  }
  core::BoundedVector<RecordPoint> small(10);
  auto st = decode_points(bytes, h, small);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code(), WireError::CapacityExceeded);
  // Ids must ascend.
  auto bad = pts;
  bad[5].id = bad[4].id;
  std::vector<uint8_t> buf(64 * 1024);
  auto e = encode_points({"a", "1", "0"}, bad, buf);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.code(), WireError::BadValue);
}

TEST(Record, UnknownMajorVersionRefused) {
  std::vector<uint8_t> buf(64);
  CborWriter w(buf);
  w.map(2), w.uint(0), w.text("rgbdmon/2"), w.uint(1), w.uint(1);
  buf.resize(w.size());
  EpochSummary s;
  auto st = decode_summary(buf, s);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code(), WireError::Unsupported);
  EXPECT_EQ(st.message(), "record: format 'rgbdmon/2': major version 2 is not supported (this build reads rgbdmon/1)");
  auto k = peek_kind(buf);
  ASSERT_FALSE(k.ok());
  EXPECT_EQ(k.code(), WireError::Unsupported);
}

TEST(Record, MinorVersionsAndUnknownKeysAreRead) {
  // rgbdmon/1.3 with an extra key 40: a newer writer of the same major version.
  const auto s = sample_summary();
  std::vector<uint8_t> buf(256);
  CborWriter w(buf);
  w.map(4), w.uint(0), w.text("rgbdmon/1.3"), w.uint(1), w.uint(1), w.uint(40), w.array(1), w.text("new"), w.uint(41),
      w.uint(0);
  buf.resize(w.size());
  EpochSummary d;
  auto st = decode_summary(buf, d);
  ASSERT_FALSE(st.ok());  // no appliance key: the error names the first missing key
  EXPECT_EQ(st.code(), WireError::MissingKey);
  EXPECT_EQ(st.message(), "record: required key 2 (appliance) is missing");
}

TEST(Record, KeysMustAscend) {
  std::vector<uint8_t> buf(64);
  CborWriter w(buf);
  w.map(3), w.uint(0), w.text("rgbdmon/1"), w.uint(2), w.text("a"), w.uint(1), w.uint(1);
  buf.resize(w.size());
  EpochSummary d;
  auto st = decode_summary(buf, d);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code(), WireError::Malformed);
  EXPECT_NE(st.message().find("keys must ascend"), std::string::npos) << st.message();
}

TEST(Record, GarbageAndMutationsNeverCrash) {
  const auto good = encoded_summary(sample_summary());
  const auto pts = encoded_points(sample_points(50));
  std::mt19937 rng(1);
  core::BoundedVector<RecordPoint> d(100);
  EpochSummary s;
  PointsHeader h;
  int rejected = 0;
  for (int i = 0; i < 3000; ++i) {
    auto a = good, b = pts;
    for (int k = 0; k < 3; ++k) {
      a[rng() % a.size()] = static_cast<uint8_t>(rng());
      b[rng() % b.size()] = static_cast<uint8_t>(rng());
    }
    a.resize(rng() % (a.size() + 1));
    rejected += !decode_summary(a, s).ok();
    (void)decode_points(b, h, d);
    (void)peek_kind(a);
  }
  EXPECT_GT(rejected, 2900);  // truncation almost always breaks it
}

TEST(Record, RecordIdIsUnique) {
  EXPECT_EQ(record_id("bridge-07", "214", RecordKind::Summary), "bridge-07/214/summary");
  EXPECT_EQ(record_id("bridge-07", "214", RecordKind::Points), "bridge-07/214/points");
}

#ifdef RGBDMON_HAVE_LIBCBOR
namespace {
int64_t lc_int(const cbor_item_t* it) {
  return cbor_isa_negint(it) ? -1 - static_cast<int64_t>(cbor_get_int(it)) : static_cast<int64_t>(cbor_get_int(it));
}
std::string lc_text(const cbor_item_t* it) {
  return std::string(reinterpret_cast<const char*>(cbor_string_handle(it)), cbor_string_length(it));
}
const cbor_item_t* lc_get(const cbor_item_t* map, uint64_t key) {
  const cbor_pair* p = cbor_map_handle(map);
  for (size_t i = 0; i < cbor_map_size(map); ++i)
    if (cbor_isa_uint(p[i].key) && cbor_get_int(p[i].key) == key) return p[i].value;
  return nullptr;
}
}  // namespace

TEST(RecordInterop, LibcborDecodesSummaryAndPoints) {
  const auto bytes = encoded_summary(sample_summary());
  cbor_load_result res;
  cbor_item_t* item = cbor_load(bytes.data(), bytes.size(), &res);
  ASSERT_NE(item, nullptr);
  EXPECT_EQ(res.error.code, CBOR_ERR_NONE);
  EXPECT_EQ(res.read, bytes.size());
  ASSERT_TRUE(cbor_isa_map(item));
  EXPECT_EQ(cbor_map_size(item), 12u);
  EXPECT_EQ(lc_text(lc_get(item, 0)), "rgbdmon/1");
  EXPECT_EQ(lc_text(lc_get(item, 2)), "bridge-07");
  EXPECT_EQ(lc_int(lc_get(item, 4)), 1654078920);
  const cbor_item_t* dh = lc_get(item, 8);
  ASSERT_TRUE(cbor_isa_array(dh));
  EXPECT_EQ(lc_int(cbor_array_handle(dh)[1]), -4210);
  const cbor_item_t* lv = cbor_array_handle(lc_get(item, 7))[1];
  EXPECT_EQ(lc_text(cbor_array_handle(lv)[0]), "LVDT2");
  EXPECT_EQ(lc_int(cbor_array_handle(lv)[1]), -1207);
  cbor_decref(&item);

  const auto pts = sample_points(3000);
  const auto pb = encoded_points(pts);
  item = cbor_load(pb.data(), pb.size(), &res);
  ASSERT_NE(item, nullptr);
  const cbor_item_t* flat = lc_get(item, 12);
  ASSERT_EQ(cbor_array_size(flat), 5 * pts.size());
  int64_t id = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    cbor_item_t** f = cbor_array_handle(flat) + 5 * i;
    id += lc_int(f[0]);
    ASSERT_EQ(id, pts[i].id);
    ASSERT_EQ(lc_int(f[3]), pts[i].dh_um);
    ASSERT_EQ(lc_int(f[4]), pts[i].sigma_dh_um);
  }
  cbor_decref(&item);
}
#endif

TEST(RecordInterop, Cbor2DecodesAndReencodesIdentically) {
  if (!have_cbor2()) GTEST_SKIP() << "python3-cbor2 not installed (/usr/bin/python3 -c 'import cbor2' fails)";
  const auto s = tmp_file("wire_summary.cbor", encoded_summary(sample_summary()));
  const auto pts = sample_points(3000);
  const auto p = tmp_file("wire_points.cbor", encoded_points(pts));
  // cbor2 decodes; its canonical (RFC 8949 §4.2) re-encoding must equal our bytes.
  const std::string py =
      "import cbor2,sys\n"
      "for f in sys.argv[1:]:\n"
      "  b=open(f,'rb').read(); d=cbor2.loads(b)\n"
      "  print(d[0], d[1], d[2], d[3], cbor2.dumps(d, canonical=True)==b)\n"
      "  if d[1]==1: print(d[4], d[7], d[8], d[11])\n"
      "  else: ids=d[12][0::5]; print(len(ids), sum(ids), d[12][3], d[12][4])\n";
  const std::string out = run("/usr/bin/python3 -c \"" + py + "\" " + s + " " + p);
  char expect[512];
  std::snprintf(expect, sizeof expect,
                "rgbdmon/1 1 bridge-07 214 True\n"
                "1654078920 [['LVDT1', 3841], ['LVDT2', -1207]] [3000, -4210, 1830, -9876, 420] 0.1.0\n"
                "rgbdmon/1 2 bridge-07 214 True\n"
                "3000 %u %d %u\n",
                pts.back().id, pts[0].dh_um, pts[0].sigma_dh_um);
  EXPECT_EQ(out, expect);
}
