// Power-loss trials (issue #6, #14 item 6): the appliance (`rgbdmon-sim run --board sim`, small
// simulated images, the uplink to a real mosquitto over mutual TLS) is killed with SIGKILL
// again and again, each time restarted on the same data directory. Two kinds of trials:
//   * kills (RandomKillsLoseNoCommittedEpochOrRecord): SIGKILL only; the kernel's page cache
//     survives, so this tests the order of the writes, not their syncing;
//   * power cuts (LazyFsCutsLoseNoCommittedEpochOrRecord): the data directory is a LazyFS
//     mount (lazyfs_mount.hpp); after the SIGKILL every unsynced byte is dropped
//     (lazyfs::clear-cache), the mount goes, and the next boot gets a fresh mount of what
//     survived. The cuts are weighted into the write windows (persist transaction, raw
//     copies with their renames, outbox, commit, uplink deletes). The kill moments are drawn from a
// seeded generator (the seed is printed): at one of the appliance's trace marks (the step
// being started, "raw files", the uplink being serviced, just after "committed <id>") plus a
// random offset, or anywhere within a few seconds of the start. After every kill:
//   * the database passes PRAGMA integrity_check;
//   * every epoch announced as committed before the kill is in it;
//   * every raw file of a stored epoch is complete (JSON parses, image ends with its end
//     marker, the scan reads in full); no temporary is taken for a file.
// At the end a clean run drains the outbox, and the broker must have received every record
// of every stored epoch (summary, and points when it has results: the same values as the
// stored results), duplicates only with identical bytes; no raw directory without an epoch.
// Printed: trials, kills per phase, records lost (must be 0), duplicates.
// Profiles: RGBDMON_POWERLOSS_TRIALS (kills, default 200; a soak: 5000), RGBDMON_POWERCUT_TRIALS
// (LazyFS cuts, default 60; the long profile: 1000), RGBDMON_POWERLOSS_SEED,
// RGBDMON_POWERLOSS_LANES (appliances killed in parallel, each on its own data, default 2).
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "core/common/bounded_vector.hpp"
#include "core/io/epoch_bundle.hpp"
#include "core/io/image_file.hpp"
#include "core/io/point_cloud.hpp"
#include "core/wire/record_codec.hpp"
#include "tests/firmware/powerloss/appliance_process.hpp"
#include "tests/firmware/powerloss/lazyfs_mount.hpp"
#include "tests/firmware/uplink/broker_fixture.hpp"

namespace fs = std::filesystem;
using powerloss_test::ApplianceProcess;
using powerloss_test::LazyFsMount;
using uplink_test::Broker;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

namespace {

long env_long(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtol(v, nullptr, 10) : fallback;
}

// Where a trial kills: after the trace mark `mark` (empty: counted from the start), a delay
// uniformly in [0, max_ms].
struct Target {
  const char* mark;
  int max_ms;
};
constexpr Target kKillTargets[] = {
    {"process", 250},     // feature matching, displacement (CPU)
    {"persist", 40},      // the epoch's rows and results (SQLite)
    {"raw files", 40},    // the raw ring's atomic copies with fsync
    {"queue", 15},        // the outbox records (SQLite)
    {"committed", 60},    // power down, console, sleep
    {"uplink", 150},      // TLS session, PUBLISH, PUBACK, outbox delete
    {"", 4000},           // anywhere: start-up, WAL recovery, image and scan, ...
};
// Power cuts go where the appliance writes: listed by weight (a mark twice = twice as often).
constexpr Target kCutTargets[] = {
    {"persist", 30},    {"persist", 30},    // epoch row, results, reports in the open transaction
    {"raw files", 30},  {"raw files", 30},  // copies into .tmp, fsync, renames, directory fsyncs
    {"queue", 10},      {"queue", 10},      // the outbox records, same transaction
    {"committed", 5},   {"committed", 30},  // just after COMMIT (its WAL fsync), power down
    {"uplink", 100},                        // PUBLISH, PUBACK, the outbox delete
    {"", 3000},                             // anywhere else: start-up, recovery, acquisition
};

constexpr const char* kTrace = "rgbdmon trace: ";

// The phase a kill landed in: the last trace mark the appliance printed.
std::string last_mark(const std::vector<std::string>& lines) {
  std::string m = "start-up";
  for (const auto& l : lines)
    if (l.rfind(kTrace, 0) == 0) m = l.substr(std::strlen(kTrace));
  if (m.rfind("committed", 0) == 0) m = "committed";
  return m;
}

std::set<std::int64_t> committed_in(const std::vector<std::string>& lines) {
  std::set<std::int64_t> ids;
  const std::string c = std::string(kTrace) + "committed ";
  for (const auto& l : lines)
    if (l.rfind(c, 0) == 0) ids.insert(std::stoll(l.substr(c.size())));
  return ids;
}

std::string tail(const std::string& s, size_t n = 3000) { return s.size() > n ? "..." + s.substr(s.size() - n) : s; }

// A small read-write view of the appliance's database (opened only while it is stopped).
class Db {
 public:
  explicit Db(const fs::path& file) { ok_ = sqlite3_open_v2(file.c_str(), &h_, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK; }
  ~Db() { sqlite3_close(h_); }
  bool ok() const { return ok_; }
  std::string text(const char* sql) {
    sqlite3_stmt* s = nullptr;
    std::string out;
    if (sqlite3_prepare_v2(h_, sql, -1, &s, nullptr) != SQLITE_OK) return std::string("error: ") + sqlite3_errmsg(h_);
    while (sqlite3_step(s) == SQLITE_ROW) {
      if (!out.empty()) out += "\n";
      const unsigned char* t = sqlite3_column_text(s, 0);
      out += t ? reinterpret_cast<const char*>(t) : "NULL";
    }
    sqlite3_finalize(s);
    return out;
  }
  // epoch id -> status
  std::map<std::int64_t, std::string> epochs() {
    std::map<std::int64_t, std::string> out;
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(h_, "SELECT id, status FROM epochs", -1, &s, nullptr) != SQLITE_OK) return out;
    while (sqlite3_step(s) == SQLITE_ROW)
      out[sqlite3_column_int64(s, 0)] = reinterpret_cast<const char*>(sqlite3_column_text(s, 1));
    sqlite3_finalize(s);
    return out;
  }
  // feature id -> dh in um as the appliance encodes it
  std::map<std::uint32_t, std::int32_t> dh_um(std::int64_t epoch) {
    std::map<std::uint32_t, std::int32_t> out;
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(h_, "SELECT feature_id, dh_mm FROM results WHERE epoch_id = ?", -1, &s, nullptr);
    sqlite3_bind_int64(s, 1, epoch);
    while (sqlite3_step(s) == SQLITE_ROW)
      out[std::uint32_t(sqlite3_column_int64(s, 0))] = std::int32_t(std::lround(sqlite3_column_double(s, 1) * 1000.0));
    sqlite3_finalize(s);
    return out;
  }

 private:
  sqlite3* h_ = nullptr;
  bool ok_ = false;
};

bool ends_with(const fs::path& f, std::string_view tailbytes) {
  std::ifstream in(f, std::ios::binary);
  in.seekg(0, std::ios::end);
  const auto size = std::streamoff(in.tellg());
  if (size < std::streamoff(tailbytes.size())) return false;
  std::string got(tailbytes.size(), '\0');
  in.seekg(size - std::streamoff(tailbytes.size()));
  in.read(got.data(), std::streamsize(got.size()));
  return got == tailbytes;
}

// Empty if the epoch's raw files are complete, else what is wrong.
std::string check_raw_epoch(const fs::path& dir) {
  for (const auto& f : fs::directory_iterator(dir)) {
    const std::string n = f.path().filename().string();
    if (n.front() == '.') return n + ": a temporary in a stored epoch";
  }
  auto meta = core::io::read_epoch_meta(dir);
  if (!meta) return "epoch.json: " + meta.message();
  const std::string ext = meta->image_file.extension().string();
  if ((ext == ".jpg" || ext == ".jpeg") && !ends_with(meta->image_file, "\xff\xd9")) return "image: no JPEG end marker";
  if (ext == ".png" && !ends_with(meta->image_file, std::string_view("IEND\xae\x42\x60\x82", 8))) return "image: no PNG IEND";
  cv::Mat grey;
  if (auto st = core::io::read_grey_image(meta->image_file, grey); !st) return "image: " + st.message();
  core::io::PointCloud cloud(400000);
  cloud.origin = meta->station;
  if (auto st = core::io::read_point_cloud(meta->scan_file, cloud); !st) return "scan: " + st.message();
  return {};
}

struct Expected {  // what the broker must have of one stored epoch
  std::string appliance, epoch;
  std::map<std::uint32_t, std::int32_t> dh;  // empty: no points record
};

struct Lane {
  int index = 0;
  fs::path dir;
  std::string appliance;
  int trials = 0;
  std::uint64_t seed = 0;
  // results
  int done = 0;
  std::map<std::string, int> kills;  // by phase (last trace mark)
  std::set<std::int64_t> committed;
  std::vector<std::string> failures;
  std::vector<Expected> expected;
  int failed_epochs = 0;
  int stored_epochs = 0;
  // power cuts: the LazyFS binary (empty = SIGKILL only) and the time spent mounting
  std::string lazyfs;
  std::chrono::milliseconds mounting{0};
};

std::string site_conf(const std::string& appliance, const Broker& b) {
  std::ostringstream c;
  c << "[appliance]\nid = " << appliance
    << "\ndata_dir = data\nschedule_interval_s = 60\nreference_epoch = 0\nraw_quota_mb = 32\n\n"
       "[capacities]\nimage_width = 320\nimage_height = 240\nscan_points = 20000\nfeatures = 2000\n\n"
       "[station]\ntolerance_mm = 3.0\npoint = CP1 10.000 25.000 1.500\npoint = CP2 -8.000 24.000 1.200\n"
       "point = CP3 0.500 30.000 3.000\n\n[alarm]\ndh_limit_mm = 5.0\nsignificance = 0.05\n\n"
       "[uplink]\nhost = localhost\nport = "
    << b.tls_port << "\nca = " << b.pki("ca.crt") << "\ncert = " << b.pki("client.crt") << "\nkey = "
    << b.pki("client.key")
    << "\nwindow = 00:00-24:00\n\n[console]\npin_file = data/console.pin\npin_attempts = 3\npin_lockout_s = 300\n"
       "socket = data/console.sock\nline_max = 200\n";
  return c.str();
}

// What the next boot sees: the data directory, or with LazyFS its backing directory.
fs::path stored_data(const Lane& lane) { return lane.dir / (lane.lazyfs.empty() ? "data" : "disk"); }

void check_after_kill(Lane& lane, int trial, const ApplianceProcess& app) {
  const fs::path data = stored_data(lane);
  Db db(data / "rgbdmon.db");
  auto fail = [&](const std::string& what) {
    lane.failures.push_back("lane " + std::to_string(lane.index) + " trial " + std::to_string(trial) + " (killed in " +
                            last_mark(app.lines()) + "): " + what + "\n" + tail(app.output(), 1500));
  };
  if (!db.ok()) return fail("cannot open the database");
  if (auto r = db.text("PRAGMA integrity_check"); r != "ok") fail("integrity_check: " + r);
  const auto epochs = db.epochs();
  for (std::int64_t id : lane.committed)
    if (!epochs.count(id)) fail("epoch " + std::to_string(id) + " was committed and is gone");
  std::error_code ec;
  for (const auto& d : fs::directory_iterator(data / "raw", ec)) {
    const std::string n = d.path().filename().string();
    if (n.size() != 12 || !d.is_directory()) continue;
    const std::int64_t id = std::stoll(n);
    if (!epochs.count(id)) continue;  // not stored: the restart removes it (checked at the end)
    if (auto why = check_raw_epoch(d.path()); !why.empty()) fail("raw epoch " + n + ": " + why);
  }
}

void run_lane(Lane& lane, const std::string& bin, const Broker& broker, const Target* targets, size_t n_targets) {
  fs::create_directories(lane.dir);
  std::optional<LazyFsMount> lazy;
  if (!lane.lazyfs.empty()) lazy.emplace(lane.lazyfs, (lane.dir / "lazyfs").string());
  // With LazyFS: mount <lane>/data over <lane>/disk for one boot.
  const auto boot = [&]() -> bool {
    if (!lazy) return true;
    std::string why;
    if (!lazy->mount((lane.dir / "disk").string(), (lane.dir / "data").string(), why)) {
      lane.failures.push_back("lane " + std::to_string(lane.index) + ": " + why);
      return false;
    }
    lane.mounting += lazy->last_mount_time();
    return true;
  };
  // The power cut: what was not synced is gone, then the mount goes.
  const auto cut = [&](int trial) -> bool {
    if (!lazy) return true;
    std::string why;
    const bool ok = lazy->cut(why);
    lazy->unmount();
    if (!ok) lane.failures.push_back("lane " + std::to_string(lane.index) + " trial " + std::to_string(trial) + ": " + why);
    return ok;
  };
  std::ofstream(lane.dir / "site.conf") << site_conf(lane.appliance, broker);
  const std::vector<std::string> argv = {bin, "run", "--board", "sim", "--config", (lane.dir / "site.conf").string(),
                                         "--data", (lane.dir / "data").string(), "--loads", "0,1,2,3,4,5"};
  std::mt19937_64 rng(lane.seed);
  for (int t = 0; t < lane.trials && lane.failures.size() < 5; ++t) {
    const Target& target = targets[rng() % n_targets];
    const int offset_ms = int(rng() % std::uint64_t(target.max_ms + 1));
    if (!boot()) return;
    ApplianceProcess app;
    if (!app.start(argv, lane.dir.string())) {
      lane.failures.push_back("cannot start " + bin);
      return;
    }
    const auto give_up = Clock::now() + std::chrono::seconds(30);
    bool alive = true;
    if (*target.mark) {
      // wait for the mark, reading the output in small slices
      const std::string want = std::string(kTrace) + target.mark;
      size_t seen = 0;
      bool hit = false;
      while (alive && !hit && Clock::now() < give_up) {
        alive = app.read_until(Clock::now() + milliseconds(5));
        for (; seen < app.lines().size() && !hit; ++seen) hit = app.lines()[seen].rfind(want, 0) == 0;
      }
      if (!hit && alive) {
        app.kill_now();
        lane.failures.push_back("lane " + std::to_string(lane.index) + " trial " + std::to_string(t) + ": no '" +
                                target.mark + "' within 30 s\n" + tail(app.output()));
        return;
      }
    }
    if (alive) alive = app.read_until(Clock::now() + milliseconds(offset_ms));
    if (!alive) {
      app.kill_now();
      lane.failures.push_back("lane " + std::to_string(lane.index) + " trial " + std::to_string(t) +
                              ": the appliance exited by itself\n" + tail(app.output()));
      return;
    }
    app.kill_now();
    if (!cut(t)) return;
    ++lane.done;
    ++lane.kills[last_mark(app.lines())];
    for (auto id : committed_in(app.lines())) lane.committed.insert(id);
    check_after_kill(lane, t, app);
  }
  if (!lane.failures.empty()) return;

  // A clean run: one epoch, then the outbox drains before it exits (and with LazyFS an
  // orderly unmount: what it leaves unsynced is dropped like after a cut).
  if (!boot()) return;
  ApplianceProcess app;
  auto clean = argv;
  clean.insert(clean.end(), {"--epochs", "1"});
  app.start(clean, lane.dir.string());
  const int rc = app.wait_exit(milliseconds(120000));
  if (!cut(-1)) return;
  if (rc != 0) {
    lane.failures.push_back("clean run exited with " + std::to_string(rc) + "\n" + tail(app.output()));
    return;
  }
  for (auto id : committed_in(app.lines())) lane.committed.insert(id);
  const fs::path data = stored_data(lane);
  Db db(data / "rgbdmon.db");
  if (auto r = db.text("PRAGMA integrity_check"); r != "ok") lane.failures.push_back("integrity_check: " + r);
  if (auto n = db.text("SELECT count(*) FROM outbox"); n != "0")
    lane.failures.push_back("the outbox still holds " + n + " records after the clean run:\n" + tail(app.output()));
  const auto epochs = db.epochs();
  for (std::int64_t id : lane.committed)
    if (!epochs.count(id)) lane.failures.push_back("epoch " + std::to_string(id) + " was committed and is gone");
  for (const auto& [id, status] : epochs) {
    ++lane.stored_epochs;
    if (status == "failed") ++lane.failed_epochs;
    lane.expected.push_back({lane.appliance, std::to_string(id), db.dh_um(id)});
  }
  for (const auto& d : fs::recursive_directory_iterator(data / "raw")) {
    const std::string n = d.path().filename().string();
    if (n.front() == '.') lane.failures.push_back(d.path().string() + ": a temporary left after a clean run");
    if (d.is_directory() && n.size() == 12 && !epochs.count(std::stoll(n)))
      lane.failures.push_back(d.path().string() + ": raw files of an epoch that is not stored");
  }
}

// The appliance binary, or empty (with why) when it cannot run here.
std::string appliance_binary(std::string& why) {
  if (auto missing = Broker::missing_tools(); !missing.empty()) {
    why = missing;
    return {};
  }
  const std::string bin = std::string(RGBDMON_BINARY_DIR) + "/bin/rgbdmon-sim";
  if (std::system((bin + " --version >/dev/null 2>&1").c_str()) != 0) {
    why = bin + " does not run on this host (a cross build under qemu)";
    return {};
  }
  return bin;
}

// Trials on `lanes` appliances, then the checks of the broker's records; `lazyfs` empty =
// SIGKILLs only, else power cuts on LazyFS.
void run_trials(const char* what, const std::string& bin, long trials, const Target* targets, size_t n_targets,
                const std::string& lazyfs) {
  const long lanes = std::max(1L, env_long("RGBDMON_POWERLOSS_LANES", 2));
  const std::uint64_t seed = std::uint64_t(env_long("RGBDMON_POWERLOSS_SEED", 20261213));
  std::printf("%s: %ld trials in %ld lanes, seed %llu (RGBDMON_POWERLOSS_SEED)\n", what, trials, lanes,
              (unsigned long long)seed);
  const fs::path dir = fs::path(RGBDMON_BINARY_DIR) / "test-tmp" /
                       ((lazyfs.empty() ? "powerloss-" : "powercut-") + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  Broker broker;
  std::string err;
  ASSERT_TRUE(broker.setup((dir / "broker").string(), err)) << err;
  ASSERT_TRUE(broker.start());
  ASSERT_TRUE(broker.start_subscriber());

  std::vector<Lane> lane(static_cast<size_t>(lanes));
  std::vector<std::thread> threads;
  const auto t0 = Clock::now();
  for (long i = 0; i < lanes; ++i) {
    Lane& l = lane[size_t(i)];
    l.index = int(i);
    l.dir = dir / ("lane-" + std::to_string(i));
    l.appliance = "rgbdmon-pl-" + std::to_string(i);
    l.trials = int(trials / lanes + (i < trials % lanes ? 1 : 0));
    l.seed = seed + std::uint64_t(i) * 0x9e3779b97f4a7c15ull;
    l.lazyfs = lazyfs;
    threads.emplace_back(run_lane, std::ref(l), bin, std::cref(broker), targets, n_targets);
  }
  for (auto& t : threads) t.join();
  const double secs = std::chrono::duration<double>(Clock::now() - t0).count();

  std::map<std::string, int> kills;
  int done = 0, stored = 0, failed_epochs = 0;
  size_t committed = 0;
  std::chrono::milliseconds mounting{0};
  std::vector<Expected> expected;
  for (const auto& l : lane) {
    for (const auto& f : l.failures) ADD_FAILURE() << f;
    for (const auto& [k, n] : l.kills) kills[k] += n;
    done += l.done;
    stored += l.stored_epochs;
    failed_epochs += l.failed_epochs;
    committed += l.committed.size();
    mounting += l.mounting;
    expected.insert(expected.end(), l.expected.begin(), l.expected.end());
  }
  std::printf("%s: %d trials %s in %.0f s; per phase (last trace mark):", what, done,
              lazyfs.empty() ? "killed" : "cut (unsynced data dropped)", secs);
  for (const auto& [k, n] : kills) std::printf(" %s %d,", k.c_str(), n);
  if (!lazyfs.empty()) std::printf("\n%s: %.0f s of it mounting LazyFS (all lanes)", what, double(mounting.count()) / 1000);
  std::printf("\n%s: %zu epochs announced committed, %d stored (%d failed epochs)\n", what, committed, stored,
              failed_epochs);
  if (::testing::Test::HasFailure()) return;
  EXPECT_EQ(done, trials);
  EXPECT_EQ(failed_epochs, 0) << "the simulated board has no faults: an epoch failed after a restart";

  // The broker: every record of every stored epoch, identical bytes for a repeated id.
  std::map<std::string, std::vector<std::vector<std::uint8_t>>> by_id;  // record id -> payloads
  std::map<std::string, core::wire::EpochSummary> summaries;
  std::map<std::string, std::map<std::uint32_t, std::int32_t>> points;
  auto collect = [&] {
    by_id.clear();
    auto got = broker.received();
    for (const auto& m : got) {
      auto kind = core::wire::peek_kind(m.payload);
      if (!kind) {
        ADD_FAILURE() << m.topic << ": " << kind.message();
        continue;
      }
      if (*kind == core::wire::RecordKind::Summary) {
        core::wire::EpochSummary s;
        if (!core::wire::decode_summary(m.payload, s)) continue;
        const std::string id = core::wire::record_id(s.appliance_id, s.epoch_id, *kind);
        by_id[id].push_back(m.payload);
        summaries[id] = s;
      } else {
        core::wire::PointsHeader h;
        core::BoundedVector<core::wire::RecordPoint> pts(100000);
        if (!core::wire::decode_points(m.payload, h, pts)) continue;
        const std::string id = core::wire::record_id(h.appliance_id, h.epoch_id, *kind);
        by_id[id].push_back(m.payload);
        auto& map = points[id];
        map.clear();
        for (const auto& p : pts) map[p.id] = p.dh_um;
      }
    }
  };
  auto missing = [&] {
    int n = 0;
    for (const auto& e : expected) {
      n += !by_id.count(core::wire::record_id(e.appliance, e.epoch, core::wire::RecordKind::Summary));
      if (!e.dh.empty()) n += !by_id.count(core::wire::record_id(e.appliance, e.epoch, core::wire::RecordKind::Points));
    }
    return n;
  };
  for (int i = 0; i < 100; ++i) {
    collect();
    if (missing() == 0) break;
    std::this_thread::sleep_for(milliseconds(100));
  }
  int lost = 0, duplicates = 0, records = 0;
  for (const auto& e : expected) {
    const auto sid = core::wire::record_id(e.appliance, e.epoch, core::wire::RecordKind::Summary);
    const auto pid = core::wire::record_id(e.appliance, e.epoch, core::wire::RecordKind::Points);
    records += 1 + !e.dh.empty();
    if (!by_id.count(sid)) {
      ++lost;
      ADD_FAILURE() << sid << ": the stored epoch's summary never reached the broker";
    } else {
      EXPECT_EQ(summaries[sid].dh.count, e.dh.size()) << sid;
    }
    if (!e.dh.empty()) {
      if (!by_id.count(pid)) {
        ++lost;
        ADD_FAILURE() << pid << ": the stored epoch's points never reached the broker";
      } else {
        EXPECT_EQ(points[pid], e.dh) << pid << ": the points record differs from the stored results";
      }
    }
  }
  for (const auto& [id, copies] : by_id) {
    duplicates += int(copies.size()) - 1;
    for (const auto& c : copies) EXPECT_EQ(c, copies.front()) << id << ": a duplicate with other bytes";
  }
  std::printf("%s: %d records expected, %d lost, %d duplicates (same id, same bytes)\n", what, records, lost,
              duplicates);
  EXPECT_EQ(lost, 0);
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

}  // namespace

TEST(PowerLoss, RandomKillsLoseNoCommittedEpochOrRecord) {
  std::string why;
  const std::string bin = appliance_binary(why);
  if (bin.empty()) GTEST_SKIP() << why;
  run_trials("power loss", bin, env_long("RGBDMON_POWERLOSS_TRIALS", 200), kKillTargets, std::size(kKillTargets), "");
}

TEST(PowerLoss, LazyFsCutsLoseNoCommittedEpochOrRecord) {
  std::string why;
  const std::string bin = appliance_binary(why);
  if (bin.empty()) GTEST_SKIP() << why;
  const std::string lazyfs = LazyFsMount::find_binary(why);
  if (lazyfs.empty()) GTEST_SKIP() << why;
  run_trials("power cut", bin, env_long("RGBDMON_POWERCUT_TRIALS", 60), kCutTargets, std::size(kCutTargets), lazyfs);
}
