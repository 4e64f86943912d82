// Device faults on the simulated board (docs/robustness.md, "Device faults"): the real
// drivers (GeoCOM, Modbus RTU over termios) against the simulated devices on ptys, the real
// storage, raw ring and uplink outbox. Each fault must end in a recorded, named failure of
// its epoch (the epoch's status and reason, or an event where the epoch itself stays good)
// and the next epoch, with the fault gone, must be healthy.
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "firmware/cycle/epoch_cycle.hpp"
#include "firmware/config/board_mapping.hpp"
#include "board/sim/sim_board.hpp"
#include "firmware/uplink/outbox.hpp"
#include "firmware/uplink/uplink.hpp"
#include "tests/firmware/cycle/no_broker.hpp"
#include "tests/firmware/cycle/sim_config.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace firmware;
using namespace std::chrono_literals;
using hal::instrument::InstrumentError;
using hal::geocom::sim::GeoComFault;

constexpr std::int64_t kTimeBase = 1796000000;  // 2026-11-29, the appliance's wall clock at start

// These trials are about the whole-bundle export (an export cut short, a scan truncated);
// the faults of the image download over FTR are in tests/firmware/cycle and hal/geocom/test.
firmware::config::Config small_config() {
  auto c = rgbdmon_test::small_sim_config("faults");
  c.instrument.image = "export";
  return c;
}

// The sim board's station with a hook before and after every call: a test injects its
// fault at a chosen point of the epoch (e.g. before the station check's first RPC).
class HookedStation final : public hal::instrument::MultiStation {
 public:
  explicit HookedStation(hal::instrument::MultiStation& s) : s_(s) {}
  std::function<void(const char*)> before, after;

  hal::instrument::Capabilities capabilities() const override { return s_.capabilities(); }
  const std::string& device() const override { return s_.device(); }
  core::Result<hal::instrument::InstrumentTime, InstrumentError> ping() override {
    return hooked("ping", [&] { return s_.ping(); });
  }
  core::Result<hal::instrument::Angles, InstrumentError> angles() override {
    return hooked("angles", [&] { return s_.angles(); });
  }
  core::Result<hal::instrument::PolarMeasurement, InstrumentError> measure() override {
    return hooked("measure", [&] { return s_.measure(); });
  }
  core::Status<InstrumentError> set_station(const hal::instrument::StationSetup& st) override {
    return hooked("set_station", [&] { return s_.set_station(st); });
  }
  core::Result<hal::instrument::StationSetup, InstrumentError> station() override {
    return hooked("station", [&] { return s_.station(); });
  }
  core::Status<InstrumentError> position(const hal::instrument::Angles& a) override {
    return hooked("position", [&] { return s_.position(a); });
  }
  core::Status<InstrumentError> take_image() override {
    return hooked("take_image", [&] { return s_.take_image(); });
  }
  core::Result<hal::instrument::InstrumentIdentity, InstrumentError> identity() override {
    return hooked("identity", [&] { return s_.identity(); });
  }
  core::Status<InstrumentError> fine_adjust() override {
    return hooked("fine_adjust", [&] { return s_.fine_adjust(); });
  }
  core::Status<InstrumentError> set_prism_target(bool prism) override {
    return hooked("set_prism_target", [&] { return s_.set_prism_target(prism); });
  }
  core::Status<InstrumentError> set_atmosphere(double t, double p) override {
    return hooked("set_atmosphere", [&] { return s_.set_atmosphere(t, p); });
  }
  core::Result<hal::instrument::DownloadedImage, InstrumentError> download_image(std::span<uint8_t> b) override {
    return hooked("download_image", [&] { return s_.download_image(b); });
  }
  core::Status<InstrumentError> delete_image(const hal::instrument::DownloadedImage& i) override {
    return hooked("delete_image", [&] { return s_.delete_image(i); });
  }

 private:
  template <class F>
  auto hooked(const char* call, F f) -> decltype(f()) {
    if (before) before(call);
    auto r = f();
    if (after) after(call);
    return r;
  }
  hal::instrument::MultiStation& s_;
};

struct RigOptions {
  std::vector<double> loads_mm = {0, 1, 2};  // below the alarm limit: no re-measurement
  int geocom_retries = 0;
  std::chrono::milliseconds acquire{20000};
  fs::path raw_dir;  // empty: <data>/raw
  std::uint64_t raw_quota = 64u << 20;
  std::int64_t time_base = kTimeBase;
  uplink::Uplink* uplink = nullptr;
};

// Board, storage and cycle on a data directory; several rigs on one directory in turn are
// restarts of the appliance.
struct Rig {
  fs::path data;
  firmware::config::Config cfg = small_config();
  storage::Storage db;
  storage::RawRing ring;
  std::unique_ptr<board::sim::SimBoard> board;
  std::unique_ptr<HookedStation> station;
  std::unique_ptr<cycle::EpochCycle> cycle;

  Rig(const fs::path& dir, const RigOptions& o = {}) : data(dir) {
    fs::create_directories(data);
    EXPECT_TRUE(db.open(data / "rgbdmon.db"));
    auto rs = ring.open(o.raw_dir.empty() ? data / "raw" : o.raw_dir, o.raw_quota, 32);
    EXPECT_TRUE(rs) << (rs ? "" : rs.message());
    board::sim::SimBoardOptions bo;
    bo.loads_mm = o.loads_mm;
    bo.scan_points = 40000;
    bo.reply_timeout = 200ms;
    bo.retries = o.geocom_retries;
    board = std::make_unique<board::sim::SimBoard>(firmware::config::board_settings(cfg), data, bo);
    auto st = board->start();
    EXPECT_TRUE(st) << (st ? "" : st.message());
    station = std::make_unique<HookedStation>(board->station());
    cycle::CycleDevices devices = board->devices();
    devices.instrument = station.get();
    devices.uplink = o.uplink;
    cycle::CycleSettings s;
    s.instrument = 2000ms;
    s.ping_attempts = 3;
    s.acquire = o.acquire;
    s.power_settle = 20ms;
    s.reports = false;
    cycle = std::make_unique<cycle::EpochCycle>(cfg, devices, db, ring, data, s);
    cycle->set_time_base(o.time_base);
    auto cs = cycle->start();
    EXPECT_TRUE(cs) << (cs ? "" : cs.message());
  }

  cycle::StoredEpoch epoch() {
    if (cycle->epochs_run() > 0) cycle->sleep_until_next();
    auto e = cycle->run_epoch_now();
    // whatever happened, the instrument is off and no taken bundle is left behind
    EXPECT_FALSE(board->gpio().level("INSTR_PWR")) << "epoch " << e.record.id;
    EXPECT_TRUE(fs::is_empty(data / "incoming")) << "epoch " << e.record.id << ": bundle left in the import store";
    return e;
  }
  int events_with(const std::string& part) {
    std::vector<storage::EventRecord> ev;
    ev.reserve(256);
    EXPECT_TRUE(db.recent_events(256, ev));
    int n = 0;
    for (const auto& e : ev) n += e.message.find(part) != std::string::npos;
    return n;
  }
  std::string stored_status(std::int64_t id) {
    auto e = db.epoch(id);
    return e ? e->status : "missing: " + e.message();
  }
};

// An epoch that must be healthy: processed against the reference, a number from the LVDT.
void expect_healthy(Rig& r, const cycle::StoredEpoch& e, const char* after) {
  EXPECT_EQ(e.record.status, "ok") << "after " << after << ": " << e.record.reason;
  EXPECT_EQ(r.stored_status(e.record.id), "ok") << after;
  EXPECT_GT(e.record.features, 100) << after;
  EXPECT_TRUE(e.record.lvdt_mm.has_value()) << after;
  EXPECT_TRUE(r.ring.has(e.record.id)) << after << ": raw files stored";
}

void expect_failed(Rig& r, const cycle::StoredEpoch& e, const std::string& step, const std::string& says) {
  EXPECT_EQ(e.record.status, "failed") << e.record.reason;
  EXPECT_EQ(r.stored_status(e.record.id), "failed");
  EXPECT_EQ(e.record.reason.rfind(step + ": ", 0), 0u) << e.record.reason;
  EXPECT_NE(e.record.reason.find(says), std::string::npos) << e.record.reason;
  EXPECT_GE(r.events_with(e.record.reason), 1) << "event for: " << e.record.reason;
  std::printf("  epoch %lld %s: %s\n", (long long)e.record.id, e.record.status.c_str(), e.record.reason.c_str());
}

// The instrument's serial adapter goes away mid-epoch (USB unplugged; its device path
// vanishes) and comes back: a brief unplug is bridged by the driver's retries and reopen;
// a long one fails the epoch, and the next wake power-cycles the instrument.
TEST(DeviceFaults, InstrumentUnpluggedMidEpochAndBack) {
  rgbdmon_test::TempDir tmp;
  RigOptions o;
  o.geocom_retries = 2;
  Rig r(tmp.file("data"), o);
  ASSERT_EQ(r.epoch().record.status, "ok");

  std::thread replug;
  r.station->before = [&](const char* call) {
    if (std::strcmp(call, "station") != 0 || replug.joinable()) return;
    r.board->geocom().power_off();
    replug = std::thread([&] {
      std::this_thread::sleep_for(150ms);
      EXPECT_TRUE(r.board->geocom().power_on());
    });
  };
  const auto bridged = r.epoch();
  replug.join();
  expect_healthy(r, bridged, "a 150 ms unplug");

  r.station->before = [&](const char* call) {
    if (std::strcmp(call, "station") == 0) r.board->geocom().power_off();  // until the power cycle
  };
  const auto lost = r.epoch();
  expect_failed(r, lost, "station check", r.board->geocom().path());
  r.station->before = nullptr;
  const auto next = r.epoch();
  expect_healthy(r, next, "unplugged");
  EXPECT_GE(r.events_with("power-cycling"), 1);
}

// The instrument answers the station check's first RPC (TMC_GetStation) wrongly once.
TEST(DeviceFaults, GeoComRepliesGarbageLateOrToAnotherRequest) {
  rgbdmon_test::TempDir tmp;
  Rig r(tmp.file("data"));
  ASSERT_EQ(r.epoch().record.status, "ok");
  const struct {
    GeoComFault fault;
    const char* says;
  } cases[] = {
      {GeoComFault::Garbage, "RPC 2009"},
      {GeoComFault::Late, "no complete answer within 200 ms"},  // 400 ms late
      {GeoComFault::WrongTrid, "replies to other transactions dropped"},
      {GeoComFault::WrongRpc, "RPC 2009"},  // the date/time reply's values
  };
  for (const auto& c : cases) {
    r.station->before = [&](const char* call) {
      if (std::strcmp(call, "station") == 0) r.board->geocom().set_fault(c.fault, 1, 400ms);
    };
    const auto bad = r.epoch();
    expect_failed(r, bad, "station check", c.says);
    r.station->before = nullptr;
    expect_healthy(r, r.epoch(), c.says);
  }
}

// Power lost mid-scan: the instrument acknowledged CAM_TakeImage, then died. Either its
// export never completes (left in the hidden directory exporters write into), or, on an
// export target without that protocol, a bundle with a truncated scan appears.
TEST(DeviceFaults, InstrumentLosesPowerMidScan) {
  rgbdmon_test::TempDir tmp;
  RigOptions o;
  o.acquire = 1500ms;
  Rig r(tmp.file("data"), o);
  ASSERT_EQ(r.epoch().record.status, "ok");
  const fs::path import = r.board->import_dir();
  auto cut_scan = [](const fs::path& bundle) {
    const fs::path scan = bundle / "scan.ply";
    ASSERT_TRUE(fs::exists(scan));
    fs::resize_file(scan, fs::file_size(scan) / 2);
  };
  auto newest_bundle = [&] {
    fs::path newest;
    for (const auto& d : fs::directory_iterator(import))
      if (d.path().filename().string()[0] != '.' && d.path() > newest) newest = d.path();
    return newest;
  };

  r.station->after = [&](const char* call) {
    if (std::strcmp(call, "take_image") != 0) return;
    const fs::path b = newest_bundle();
    cut_scan(b);
    fs::rename(b, import / ("." + b.filename().string() + ".partial"));  // never renamed into place
    r.board->geocom().power_off();
  };
  const auto never = r.epoch();
  expect_failed(r, never, "image and scan", "no complete bundle");
  r.station->after = nullptr;
  expect_healthy(r, r.epoch(), "an export that never completed");
  EXPECT_GE(r.events_with("power-cycling"), 1);

  r.station->after = [&](const char* call) {
    if (std::strcmp(call, "take_image") == 0) cut_scan(newest_bundle());
  };
  const auto cut = r.epoch();
  expect_failed(r, cut, "image and scan", "scan.ply");
  EXPECT_FALSE(cut.record.mean_dh_mm.has_value()) << "no number from a truncated scan";
  r.station->after = nullptr;
  expect_healthy(r, r.epoch(), "a truncated scan");
}

// LVDT faults: the epoch is measured and stored (the LVDT is the contact reference, not a
// precondition), its LVDT value is empty, never a number, and an event names the state.
TEST(DeviceFaults, LvdtOverRangeWrongReplyAndUnplugged) {
  rgbdmon_test::TempDir tmp;
  Rig r(tmp.file("data"));
  ASSERT_EQ(r.epoch().record.status, "ok");
  const struct {
    const char* name;
    std::function<void(bool on)> inject;
    const char* event;
  } cases[] = {
      {"over range",
       [&](bool on) {
         r.board->station().set_lvdt_fault(on ? hal::lvdt::LvdtStatus::OverRange : hal::lvdt::LvdtStatus::Ok);
       },
       "lvdt: LVDT1 out of range"},
      {"reply from another slave",
       [&](bool on) {
         if (on) r.board->lvdt_device().set_fault(hal::lvdt::sim::ModbusFault::WrongSlave, 1);
       },
       "expected slave 1"},
      {"unplugged",
       [&](bool on) {
         if (on) r.board->lvdt_device().power_off();
         else EXPECT_TRUE(r.board->lvdt_device().power_on());
       },
       "lvdt: LVDT1 error"},
  };
  for (const auto& c : cases) {
    const int events_before = r.events_with(c.event);
    c.inject(true);
    const auto e = r.epoch();
    EXPECT_EQ(e.record.status, "ok") << c.name << ": " << e.record.reason;
    EXPECT_FALSE(e.record.lvdt_mm.has_value()) << c.name;
    auto stored = r.db.epoch(e.record.id);
    ASSERT_TRUE(stored);
    EXPECT_FALSE(stored->lvdt_mm.has_value()) << c.name;
    EXPECT_EQ(r.events_with(c.event), events_before + 1) << c.name;
    c.inject(false);
    expect_healthy(r, r.epoch(), c.name);
  }
}

// The wall clock is set back (an RTC that lost its time, an NTP step) before the appliance
// restarts: the epochs go on, the first epoch after the jump names it in an event.
TEST(DeviceFaults, ClockJumpsBackAcrossARestart) {
  rgbdmon_test::TempDir tmp;
  const fs::path data = tmp.file("data");
  std::int64_t last_id = 0;
  {
    Rig before(data);
    ASSERT_EQ(before.epoch().record.status, "ok");
    const auto e = before.epoch();
    ASSERT_EQ(e.record.status, "ok");
    last_id = e.record.id;
  }
  RigOptions o;
  o.time_base = kTimeBase - 86400;  // a day behind
  Rig after(data, o);
  ASSERT_EQ(after.cycle->reference_epoch(), 1) << "the reference survives the restart";
  const auto jumped = after.epoch();
  expect_healthy(after, jumped, "the clock went back");
  EXPECT_GT(jumped.record.id, last_id);
  EXPECT_LT(jumped.record.time, after.db.epoch(last_id)->time);
  EXPECT_EQ(after.events_with("(the clock went back)"), 1);
  expect_healthy(after, after.epoch(), "the clock went back");
  EXPECT_EQ(after.events_with("(the clock went back)"), 1) << "only the first epoch after the jump";
}

using rgbdmon_test::NoBroker;

// Records deferred before the clock went back must not wait for the clock to catch up.
TEST(DeviceFaults, ClockJumpBackDoesNotStrandDeferredRecords) {
  rgbdmon_test::TempDir tmp;
  uplink::Outbox outbox;
  ASSERT_TRUE(outbox.open(tmp.file("outbox.db")));
  NoBroker channel;
  uplink::MqttSession session(channel, {"faults", "broker.invalid", 8883});
  uplink::UplinkConfig uc;
  uc.max_points = 16;
  uplink::Uplink link(outbox, session, uc);
  core::wire::EpochSummary s;
  s.appliance_id = "faults";
  s.epoch_id = "7";
  s.reference_epoch = "1";
  const std::int64_t t = kTimeBase * 1000;
  ASSERT_TRUE(link.submit(s, {}, t));
  EXPECT_FALSE(link.service(t));  // unreachable: deferred by the backoff
  ASSERT_EQ(channel.connects, 1);
  for (int i = 0; i < 12; ++i) (void)link.service(*outbox.next_attempt_ms());  // backoff at its cap
  const int tried = channel.connects;
  const std::int64_t back = t - 86400 * 1000LL;
  EXPECT_FALSE(link.service(back)) << "the record is tried again at once";
  EXPECT_EQ(channel.connects, tried + 1);
  auto next = outbox.next_attempt_ms();
  ASSERT_TRUE(next);
  EXPECT_LE(*next, back + uc.backoff_max_ms);
  EXPECT_EQ(*outbox.pending(), 1);
}

// A mounted tmpfs of `mb` MiB for the raw ring (unmounted at the end); skips unprivileged.
struct SmallDisk {
  fs::path dir;
  bool mounted = false;
  std::string why;
  SmallDisk(const fs::path& d, int mb) : dir(d) {
    fs::create_directories(dir);
    const std::string opts = "size=" + std::to_string(mb) + "m";
    mounted = ::mount("rgbdmon-faults", dir.c_str(), "tmpfs", 0, opts.c_str()) == 0;
    if (!mounted) why = std::strerror(errno);
  }
  ~SmallDisk() {
    if (mounted) ::umount2(dir.c_str(), MNT_DETACH);
  }
  // Fills the file system (one file), leaving `keep` bytes free.
  void fill(std::uint64_t keep = 0) {
    const auto free = fs::space(dir).available;
    std::ofstream f(dir / "filler", std::ios::binary);
    std::vector<char> block(65536, 'x');
    for (std::uint64_t n = 0; n + keep < free && f; n += block.size()) f.write(block.data(), std::streamsize(block.size()));
  }
};

// The disk of the raw data fills up (another writer; here a filler file): the epoch is
// stored as failed naming ENOSPC, the taken bundle is not left behind, the reference's raw
// files are intact; once there is room again the next epoch is healthy.
TEST(DeviceFaults, DiskFull) {
  rgbdmon_test::TempDir tmp;
  SmallDisk disk(tmp.file("rawfs"), 8);
  if (!disk.mounted) GTEST_SKIP() << "cannot mount a tmpfs for the full disk (" << disk.why << "; needs root)";
  RigOptions o;
  o.raw_dir = disk.dir / "raw";
  Rig r(tmp.file("data"), o);
  const auto ref = r.epoch();
  ASSERT_EQ(ref.record.status, "ok");
  std::vector<std::string> ref_files;
  ASSERT_TRUE(r.ring.files(ref.record.id, ref_files));

  disk.fill();
  const auto full = r.epoch();
  expect_failed(r, full, "persist", "No space left on device");
  EXPECT_TRUE(full.record.mean_dh_mm.has_value()) << "the results were stored before the raw files";
  std::vector<std::string> files;
  ASSERT_TRUE(r.ring.files(ref.record.id, files));
  EXPECT_EQ(files, ref_files) << "the reference's raw files are untouched";

  fs::remove(disk.dir / "filler");
  expect_healthy(r, r.epoch(), "the disk was full");
}

// The raw-data quota: ordinary epochs evict the oldest raw files but never the
// reference's; an epoch too large to fit beside the reference (here an extra 1.5-epoch file
// in its export) fails naming the quota, and the next, ordinary epoch fits again.
TEST(DeviceFaults, RawQuotaReached) {
  rgbdmon_test::TempDir tmp;
  const fs::path data = tmp.file("data");
  std::uint64_t epoch_bytes = 0;
  {
    Rig first(data);
    ASSERT_EQ(first.epoch().record.status, "ok");
    epoch_bytes = first.ring.used_bytes();
    ASSERT_GT(epoch_bytes, 0u);
  }
  RigOptions o;
  o.raw_quota = epoch_bytes * 5 / 2;  // the reference and one more epoch
  Rig r(data, o);
  const auto a = r.epoch();
  expect_healthy(r, a, "the first epoch beside the reference");
  const auto b = r.epoch();
  expect_healthy(r, b, "quota reached");
  EXPECT_FALSE(r.ring.has(a.record.id)) << "the oldest epoch's raw files were evicted";
  EXPECT_TRUE(r.ring.has(1)) << "never the reference's";

  r.station->after = [&](const char* call) {
    if (std::strcmp(call, "take_image") != 0) return;
    fs::path newest;
    for (const auto& d : fs::directory_iterator(r.board->import_dir()))
      if (d.path() > newest) newest = d.path();
    std::ofstream(newest / "panorama.raw", std::ios::binary) << std::string(epoch_bytes * 3 / 2, 'p');
  };
  const auto big = r.epoch();
  expect_failed(r, big, "persist", "raw ring: no room");
  r.station->after = nullptr;
  expect_healthy(r, r.epoch(), "an epoch beyond the quota");
  EXPECT_TRUE(r.ring.has(1));
  EXPECT_LE(r.ring.used_bytes(), o.raw_quota);
}

}  // namespace
