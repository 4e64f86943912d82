// A console session through a real pseudo-terminal against the console server: every
// command, good and bad, as a technician would type it; plus a session over the UNIX
// socket through the attach client.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "firmware/console/attach_client.hpp"
#include "firmware/console/console_server.hpp"
#include "firmware/console/pin_file.hpp"
#include "firmware/console/pin_store.hpp"
#include "temp_dir.hpp"
#include "tests/firmware/console/console_site.hpp"

using namespace firmware::console;
using namespace firmware;
namespace fs = std::filesystem;

namespace {

class FakeControl final : public ApplianceControl {
 public:
  std::atomic<int> epochs_run{0};
  std::atomic<std::int64_t> reference{0};
  std::atomic<int> config_changes{0};
  storage::Storage* db = nullptr;

  ApplianceStatus status() override {
    ApplianceStatus s;
    s.state = "sleeping";
    s.last_epoch = 3;
    s.next_epoch_time = "2026-06-01T13:00:00Z";
    return s;
  }
  core::Result<EpochOutcome, ControlError> run_epoch() override {
    ++epochs_run;
    storage::EpochRecord e{0, "2026-06-01T12:30:00Z", "ok", "", 900, 0.2, 0.9, 3.9, false, false};
    auto id = db->add_epoch(e);
    return EpochOutcome{id.value(), "900 features, max dh 0.90 mm, no alarm"};
  }
  core::Result<std::vector<LvdtValue>, ControlError> read_lvdt() override {
    return std::vector<LvdtValue>{{"LVDT1", 3.841, LvdtState::Ok, ""}, {"LVDT2", std::nullopt, LvdtState::NoProbe, ""}};
  }
  core::Result<InstrumentInfo, ControlError> ping_instrument() override {
    return core::fail(ControlError::Timeout, "no answer within 3000 ms");
  }
  core::Result<StationCheckReport, ControlError> check_station() override {
    return StationCheckReport{{{"CP1", 0.8, true}, {"CP2", 4.2, false}}, 3.0, false};
  }
  std::vector<SelfTestItem> self_test() override { return {{"lvdt", true, "2 probes"}, {"gpio", false, "no chip"}}; }
  void reference_changed(std::int64_t id) override { reference = id; }
  void config_changed(const firmware::config::Config&) override { ++config_changes; }
};

const char* kSections = R"(# site file of the console test
[appliance]
id = pty-test
data_dir = DATA
[station]
point = CP1 1 2 3
point = CP2 4 5 6
[alarm]
# the limit that config set changes
dh_limit_mm = 5.0
)";
const char* kConsoleKeys = "pin_attempts = 3\npin_lockout_s = 300\nline_max = 60\n";

class ConsolePty : public ::testing::Test {
 protected:
  TempDir dir{"console-pty"};
  fs::path site = dir.path / "rgbdmon.conf";
  ConfigEditor config;
  storage::Storage db;
  storage::RawRing ring;
  FakeControl control;
  std::atomic<std::int64_t> now_ms{1000000};
  std::unique_ptr<PinStore> pin_store;
  std::unique_ptr<core::console::PinGuard> guard;
  std::unique_ptr<ConsoleServices> services;
  std::unique_ptr<ConsoleServer> server;
  std::atomic<bool> stop{false};
  std::thread thread;
  int master = -1;

  void SetUp() override {
    std::ofstream(site) << rgbdmon_test::console_site(kSections, kConsoleKeys, dir.path.string());
    ASSERT_TRUE(config.load("", site));
    ASSERT_TRUE(db.open(dir.path / storage::Storage::kFileName));
    ASSERT_TRUE(ring.open(dir.path / "raw", 1 << 20, 64));
    control.db = &db;
    // Epochs 1 (ok, raw files), 2 (failed), 3 (ok, results, raw files), 4 (ok, raw evicted).
    storage::EpochRecord ok{0, "2026-06-01T10:00:00Z", "ok", "", 1000, 0.1, 0.4, 3.8, false, false};
    storage::EpochRecord failed{0, "2026-06-01T11:00:00Z", "failed", "instrument timeout", 0, {}, {}, {}, false, false};
    storage::EpochRecord alarm{0, "2026-06-01T12:00:00Z", "ok", "", 1100, 2.5, 6.2, 4.1, true, true};
    ASSERT_EQ(db.add_epoch(ok).value(), 1);
    ASSERT_EQ(db.add_epoch(failed).value(), 2);
    ASSERT_EQ(db.add_epoch(alarm).value(), 3);
    ASSERT_EQ(db.add_epoch(ok).value(), 4);
    std::vector<storage::ResultRow> rows;
    for (int i = 0; i < 20; ++i) rows.push_back({i, 10.0 * i, 20, 10.0 * i + 0.5, 20.5, 0.1, 0.2, -0.3 * i, 0.4, 0.2});
    ASSERT_TRUE(db.add_results(3, rows));
    ASSERT_TRUE(db.set_reference(1));
    ASSERT_TRUE(ring.store(1, "image.jpg", "jpeg"));
    ASSERT_TRUE(ring.store(1, "scan.ply", "ply"));
    ASSERT_TRUE(ring.store(3, "image.jpg", "jpeg"));
    ring.protect(1);
    ASSERT_TRUE(db.add_event({0, "2026-06-01T12:00:05Z", "error", "cycle", "ALARM: dh -6.2 mm at feature 19"}));
    ASSERT_TRUE(write_pin_file(config.config().console.pin_file, "2468", 1000));  // few rounds: fast under qemu
    auto pin = read_pin_file(config.config().console.pin_file);
    ASSERT_TRUE(pin && *pin);
    pin_store = std::make_unique<PinStore>(config.config().console.pin_file, std::move(*pin));
    guard = std::make_unique<core::console::PinGuard>(pin_store->verifier(), 3, 300000, [this] { return now_ms.load(); });
    services.reset(new ConsoleServices{config, db, &ring, control, *guard, "",
                                       [] { return std::string("2026-06-01T12:34:56Z"); }});
    server = std::make_unique<ConsoleServer>(*services);

    master = ::posix_openpt(O_RDWR | O_NOCTTY);
    ASSERT_GE(master, 0);
    ASSERT_EQ(::grantpt(master), 0);
    ASSERT_EQ(::unlockpt(master), 0);
    const std::string slave = ::ptsname(master);
    ASSERT_TRUE(server->open_tty(slave));
    thread = std::thread([this] { server->serve(stop, 20); });
    const std::string banner = read_until_prompt();
    ASSERT_NE(banner.find("rgbdmon console on pty-test - type 'help' for the commands"), std::string::npos) << banner;
  }

  void TearDown() override {
    stop = true;
    if (thread.joinable()) thread.join();
    server.reset();
    if (master >= 0) ::close(master);
  }

  // Everything the console sends until it shows a prompt again.
  std::string read_until_prompt() {
    std::string got;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (std::chrono::steady_clock::now() < deadline) {
      if (got.size() >= 9) {
        const std::string tail = got.substr(got.size() - 9);
        if (tail == "rgbdmon> " || tail == "rgbdmon# ") return got;
      }
      pollfd p{master, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      char buf[4096];
      const ssize_t r = ::read(master, buf, sizeof buf);
      if (r <= 0) break;
      got.append(buf, size_t(r));
    }
    ADD_FAILURE() << "no prompt; got: " << got;
    return got;
  }

  // Types `keys` (a line with its CR) and returns the output between the echo and the
  // prompt; checks the 80-column, no-tab, CRLF rules on every line.
  std::string type(const std::string& keys) {
    EXPECT_EQ(::write(master, keys.data(), keys.size()), ssize_t(keys.size()));
    std::string got = read_until_prompt();
    const size_t echo_end = got.find("\r\n");
    std::string body = echo_end == std::string::npos ? got : got.substr(echo_end + 2);
    body.resize(body.size() >= 9 ? body.size() - 9 : 0);
    EXPECT_EQ(body.find('\t'), std::string::npos) << body;
    size_t start = 0;
    while (start < body.size()) {
      const size_t end = body.find("\r\n", start);
      EXPECT_NE(end, std::string::npos) << "line without CRLF in: " << body;
      if (end == std::string::npos) break;
      // 80 columns, except a single word longer than that (a path of a deep checkout),
      // which the console puts whole on a line of its own rather than cutting it.
      const std::string l = body.substr(start, end - start);
      if (l.size() > 80u) {
        EXPECT_EQ(l.find(' ', l.find_first_not_of(' ')), std::string::npos) << "a wrapped line over 80: " << l;
      }
      EXPECT_EQ(body.substr(start, end - start).find('\n'), std::string::npos);
      start = end + 2;
    }
    return body;
  }
  std::string cmd(const std::string& line) { return type(line + "\r"); }

  // Types like a person on a 9600-baud line: one byte at a time, a millisecond apart, so
  // an escape sequence arrives split over several reads. Returns what came back once
  // `until` is in it (or what there is after 5 s).
  std::string keys(const std::string& bytes, const std::string& until) {
    for (char c : bytes) {
      EXPECT_EQ(::write(master, &c, 1), 1);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::string got;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (got.find(until) == std::string::npos && std::chrono::steady_clock::now() < deadline) {
      pollfd p{master, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      char buf[4096];
      const ssize_t r = ::read(master, buf, sizeof buf);
      if (r <= 0) break;
      got.append(buf, size_t(r));
    }
    EXPECT_NE(got.find(until), std::string::npos) << "waited for: " << until << "\ngot: " << got;
    return got;
  }
};

bool has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

}  // namespace

TEST_F(ConsolePty, HelpListsEveryCommand) {
  const std::string h = cmd("help");
  for (const char* c : {"status", "epoch run", "epoch list [N]", "epoch show N", "reference set N", "lvdt read",
                        "instrument ping", "station check", "config show [SECTION]", "config set KEY VALUE",
                        "log [N]", "selftest", "login PIN", "logout", "exit", "help [CMD]"})
    EXPECT_TRUE(has(h, c)) << c << "\n" << h;
  size_t lines = 0;  // one line per command: no summary wraps
  for (size_t p = h.find("\r\n"); p != std::string::npos; p = h.find("\r\n", p + 2)) ++lines;
  EXPECT_EQ(lines, 18u) << h;
  const std::string d = cmd("help reference set");
  EXPECT_TRUE(has(d, "usage: reference set N\r\n")) << d;
  EXPECT_TRUE(has(d, "(needs login)")) << d;
  EXPECT_TRUE(has(cmd("help epoch"), "usage: epoch show N"));
  EXPECT_TRUE(has(cmd("help nothing"), "error: no command 'nothing'"));
}

TEST_F(ConsolePty, StatusAndEpochCommands) {
  const std::string s = cmd("status");
  EXPECT_TRUE(has(s, "  appliance           pty-test\r\n")) << s;
  EXPECT_TRUE(has(s, "  state               sleeping\r\n")) << s;
  EXPECT_TRUE(has(s, "  reference epoch     1\r\n")) << s;
  EXPECT_TRUE(has(s, "  epochs stored       4\r\n")) << s;
  EXPECT_TRUE(has(s, "  login               not logged in\r\n")) << s;
  EXPECT_TRUE(has(s, "raw ring")) << s;

  const std::string list = cmd("epoch list");
  EXPECT_TRUE(has(list, "      id  time                  status   feat  mean dh   max dh  lvdt mm  alarm")) << list;
  EXPECT_TRUE(has(list, "R      1  2026-06-01T10:00:00Z  ok       1000     0.10     0.40    3.800  -\r\n")) << list;
  EXPECT_TRUE(has(list, "       3  2026-06-01T12:00:00Z  ok       1100     2.50     6.20    4.100  ALARM\r\n")) << list;
  EXPECT_TRUE(has(list, "       2  2026-06-01T11:00:00Z  failed      0        -        -        -  -\r\n")) << list;
  const std::string two = cmd("epoch list 2");
  EXPECT_TRUE(has(two, "       4  ") && has(two, "       3  ") && !has(two, "       2  ")) << two;
  EXPECT_EQ(cmd("epoch list abc"), "error: 'abc' is not a count (a number 1 .. 200)\r\n");
  EXPECT_EQ(cmd("epoch list 0"), "error: '0' is not a count (a number 1 .. 200)\r\n");
  EXPECT_EQ(cmd("epoch list 1 2"), "error: epoch list: too many arguments\r\nusage: epoch list [N]\r\n");

  const std::string show = cmd("epoch show 3");
  EXPECT_TRUE(has(show, "  alarm               YES\r\n")) << show;
  EXPECT_TRUE(has(show, "  largest of 20 results:\r\n")) << show;
  EXPECT_TRUE(has(show, "          19       0.10       0.20      -5.70       0.20\r\n")) << show;
  EXPECT_TRUE(has(show, "  raw files           image.jpg\r\n")) << show;
  const std::string failed = cmd("epoch show 2");
  EXPECT_TRUE(has(failed, "  reason              instrument timeout\r\n")) << failed;
  EXPECT_TRUE(has(failed, "raw files           none (evicted or never stored)")) << failed;
  EXPECT_EQ(cmd("epoch show 99"), "error: no epoch 99 (see 'epoch list')\r\n");
  EXPECT_EQ(cmd("epoch show"), "error: epoch show: missing argument\r\nusage: epoch show N\r\n");
  EXPECT_EQ(cmd("epoch show -1"), "error: '-1' is not an epoch id (a number 1 .. 999999999999999)\r\n");
  EXPECT_EQ(cmd("epoch"), "error: epoch needs a subcommand: epoch run, epoch cancel, epoch list, epoch show\r\n");

  EXPECT_EQ(cmd("epoch run"), "epoch 5 done: 900 features, max dh 0.90 mm, no alarm\r\n");
  EXPECT_EQ(control.epochs_run.load(), 1);
  EXPECT_TRUE(has(cmd("epoch list 1"), "       5  2026-06-01T12:30:00Z  ok"));
}

TEST_F(ConsolePty, DeviceCommandsGoThroughTheApplianceControl) {
  EXPECT_EQ(cmd("lvdt read"), "  LVDT1               3.841 mm\r\n  LVDT2               no probe\r\n");
  EXPECT_EQ(cmd("instrument ping"),
            "error: instrument ping: timeout: no answer within 3000 ms\r\n");
  const std::string st = cmd("station check");
  EXPECT_TRUE(has(st, "  CP1                     0.80 mm  ok\r\n")) << st;
  EXPECT_TRUE(has(st, "  CP2                     4.20 mm  BEYOND TOLERANCE\r\n")) << st;
  EXPECT_TRUE(has(st, "STATION MOVED: beyond the tolerance of 3.00 mm\r\n")) << st;
  const std::string self = cmd("selftest");
  EXPECT_TRUE(has(self, "  PASS  database     quick_check ok\r\n")) << self;
  EXPECT_TRUE(has(self, "  PASS  journal      journal_mode wal\r\n")) << self;
  EXPECT_TRUE(has(self, "  PASS  pin          PIN set\r\n")) << self;
  EXPECT_TRUE(has(self, "  FAIL  gpio         no chip\r\n")) << self;
  EXPECT_TRUE(has(self, "selftest: 5 passed, 1 failed\r\n")) << self;
  EXPECT_EQ(cmd("lvdt"), "error: lvdt needs a subcommand: lvdt read\r\n");
  EXPECT_EQ(cmd("lvdt write 3"), "error: unknown subcommand 'write' of lvdt (try: lvdt read)\r\n");
}

TEST_F(ConsolePty, ConfigShowAndSetWithLogin) {
  const std::string all = cmd("config show");
  EXPECT_TRUE(has(all, "appliance.id = pty-test\r\n")) << all;
  EXPECT_TRUE(has(all, "station.point = CP2 4.0000 5.0000 6.0000\r\n")) << all;
  EXPECT_EQ(cmd("config show alarm"), "alarm.dh_limit_mm = 5\r\nalarm.significance = 0.05\r\n");
  EXPECT_EQ(cmd("config show wifi"), "error: no section 'wifi' (see 'config show')\r\n");

  EXPECT_EQ(cmd("config set alarm.dh_limit_mm 7.5"),
            "error: config set changes the appliance: log in first with 'login PIN'\r\n");
  EXPECT_EQ(cmd("reference set 3"), "error: reference set changes the appliance: log in first with 'login PIN'\r\n");
  EXPECT_EQ(cmd("login 1111"), "error: wrong PIN (2 attempts left)\r\n");
  EXPECT_EQ(type("login 2468\r"), "logged in\r\n");
  EXPECT_TRUE(has(cmd("status"), "  login               logged in\r\n"));

  EXPECT_EQ(cmd("config set alarm.dh_limit_mm 9999"),
            "error: [alarm] dh_limit_mm = '9999': out of range (allowed: number 0.1 .. 1000\r\n  mm)\r\n");
  EXPECT_EQ(cmd("config set nosuch.key 1"), "error: unknown key nosuch.key (see 'config show')\r\n");
  EXPECT_EQ(cmd("config set dh_limit_mm 1"), "error: 'dh_limit_mm' is not SECTION.KEY (see 'config show')\r\n");
  EXPECT_EQ(cmd("config set alarm.dh_limit_mm \"1 #x\""), "error: a value cannot contain '#' or a line break\r\n");
  EXPECT_EQ(cmd("config set alarm.dh_limit_mm"),
            "error: config set: missing argument\r\nusage: config set KEY VALUE\r\n");
  const std::string set = cmd("config set alarm.dh_limit_mm 7.5");
  // The site file's path is whole, on this line or (a long checkout path) the next one.
  const std::string site_path = site.string();
  EXPECT_TRUE(has(set, "alarm.dh_limit_mm = 7.5\r\nsaved to " + site_path) ||
              has(set, "alarm.dh_limit_mm = 7.5\r\nsaved to\r\n  " + site_path + "\r\n"))
      << set;
  EXPECT_EQ(control.config_changes.load(), 1);
  EXPECT_EQ(cmd("config show alarm"), "alarm.dh_limit_mm = 7.5\r\nalarm.significance = 0.05\r\n");
  std::stringstream file;
  file << std::ifstream(site).rdbuf();
  EXPECT_TRUE(has(file.str(), "# the limit that config set changes\ndh_limit_mm = 7.5\n")) << file.str();
  EXPECT_TRUE(cmd("config set uplink.host office.example.org").find("saved to") != std::string::npos);
  file.str("");
  file << std::ifstream(site).rdbuf();
  EXPECT_TRUE(has(file.str(), "[uplink]\nhost = office.example.org\n")) << file.str();

  EXPECT_EQ(cmd("reference set 2"), "error: epoch 2 has no raw files left (evicted or never stored); pick another\r\n");
  EXPECT_EQ(cmd("reference set 99"), "error: no epoch 99 (see 'epoch list')\r\n");
  EXPECT_EQ(cmd("reference set 3"), "reference epoch is now 3; later results are relative to it\r\n");
  EXPECT_EQ(db.reference().value(), 3);
  EXPECT_EQ(ring.protected_epoch(), 3);
  EXPECT_EQ(control.reference.load(), 3);

  const std::string log = cmd("log");
  EXPECT_TRUE(has(log, "2026-06-01T12:34:56Z info  console  reference epoch set to 3\r\n")) << log;
  EXPECT_TRUE(has(log, "config set alarm.dh_limit_mm = 7.5")) << log;
  EXPECT_TRUE(has(log, "warn  console  wrong PIN")) << log;
  EXPECT_TRUE(has(log, "error cycle    ALARM: dh -6.2 mm at feature 19\r\n")) << log;
  const std::string log1 = cmd("log 1");
  EXPECT_EQ(log1, "2026-06-01T12:34:56Z info  console  reference epoch set to 3\r\n");
  EXPECT_EQ(cmd("log x"), "error: 'x' is not a count (a number 1 .. 200)\r\n");

  EXPECT_EQ(cmd("logout"), "logged out\r\n");
  EXPECT_EQ(cmd("config set alarm.dh_limit_mm 6"),
            "error: config set changes the appliance: log in first with 'login PIN'\r\n");
}

TEST_F(ConsolePty, WrongPinsLockTheLoginUntilTheClockPasses) {
  EXPECT_EQ(cmd("login 0000"), "error: wrong PIN (2 attempts left)\r\n");
  EXPECT_EQ(cmd("login 0001"), "error: wrong PIN (1 attempts left)\r\n");
  EXPECT_EQ(cmd("login 0002"), "error: wrong PIN; login locked for 300 s\r\n");
  EXPECT_EQ(cmd("login 2468"), "error: too many wrong PINs: login locked for 300 s more\r\n");
  EXPECT_TRUE(has(cmd("status"), "locked for 300 s (too many wrong PINs)"));
  now_ms += 299000;
  EXPECT_EQ(cmd("login 2468"), "error: too many wrong PINs: login locked for 1 s more\r\n");
  now_ms += 1000;
  EXPECT_EQ(cmd("login 2468"), "logged in\r\n");
  EXPECT_EQ(cmd("login"), "error: login: missing argument\r\nusage: login PIN\r\n");
}

TEST_F(ConsolePty, LineEditingAndBadInput) {
  EXPECT_TRUE(has(type("statt\x7fus\r"), "  appliance           pty-test"));  // backspace
  EXPECT_TRUE(has(type("xx\x15status\r"), "  appliance"));                       // Ctrl-U
  EXPECT_TRUE(has(type("\x1b[A\r"), "  appliance"));  // Up recalls the last line (LineEditing tests the keys)
  EXPECT_EQ(cmd("frobnicate"), "error: unknown command 'frobnicate' (type 'help' for the list)\r\n");
  EXPECT_EQ(cmd("sh -c reboot"), "error: unknown command 'sh' (type 'help' for the list)\r\n");
  EXPECT_EQ(cmd("status; reboot"), "error: unknown command 'status;' (type 'help' for the list)\r\n");
  EXPECT_EQ(cmd("config set a \"b"), "error: unterminated quote at column 14\r\n");
  EXPECT_EQ(cmd("1 2 3 4 5 6 7 8 9"), "error: more than 8 words\r\n");
  EXPECT_EQ(cmd(""), "");
  EXPECT_EQ(cmd(std::string(100, 'a')), "error: line longer than 60 characters; discarded\r\n");
  EXPECT_EQ(type("junk\x03"), "");  // Ctrl-C: a fresh prompt
  // exit ends the session; the serial console starts a new one at once.
  const std::string bye = "exit\r";
  ASSERT_EQ(::write(master, bye.data(), bye.size()), ssize_t(bye.size()));
  const std::string again = read_until_prompt();
  EXPECT_TRUE(has(again, "bye\r\nrgbdmon console on pty-test")) << again;
  EXPECT_TRUE(has(cmd("status"), "  login               not logged in"));
}

TEST_F(ConsolePty, AttachOverTheUnixSocket) {
  stop = true;  // serve the socket from this test's own thread below
  thread.join();
  // A UNIX socket's path has at most 107 bytes: this one lives in /tmp, not in the build
  // tree, so that the test runs from any checkout path (the server refuses a longer one
  // with a message; ConsoleServer::listen).
  const std::string sock = (fs::temp_directory_path() / ("rgbdmon-console-" + std::to_string(::getpid()) + ".sock")).string();
  ASSERT_TRUE(server->listen(sock));
  int in[2], out[2];
  ASSERT_EQ(::pipe(in), 0);
  ASSERT_EQ(::pipe(out), 0);
  const std::string keys = "status\repoch show 99\rexit\r";
  ASSERT_EQ(::write(in[1], keys.data(), keys.size()), ssize_t(keys.size()));
  ::close(in[1]);
  stop = false;
  thread = std::thread([this] { server->serve(stop, 20); });
  EXPECT_EQ(attach_console(sock, in[0], out[1]), 0);
  ::close(out[1]);
  std::string got;
  char buf[4096];
  ssize_t r;
  while ((r = ::read(out[0], buf, sizeof buf)) > 0) got.append(buf, size_t(r));
  ::close(in[0]);
  ::close(out[0]);
  EXPECT_TRUE(has(got, "rgbdmon console on pty-test")) << got;
  EXPECT_TRUE(has(got, "  appliance           pty-test\r\n")) << got;
  EXPECT_TRUE(has(got, "error: no epoch 99 (see 'epoch list')\r\n")) << got;
  EXPECT_TRUE(has(got, "bye\r\n")) << got;
  const std::string nobody = (fs::temp_directory_path() / ("rgbdmon-nobody-" + std::to_string(::getpid()) + ".sock")).string();
  EXPECT_EQ(attach_console(nobody, in[0], out[1]), 1);  // no appliance listening there
  stop = true;
  thread.join();
  ::unlink(sock.c_str());
}

// Issue 15 item 2: history, completion and editing as a technician types them.
TEST_F(ConsolePty, HistoryCompletionAndEditingAsAPersonTypes) {
  // Tab completes the command word by word and a config section from the schema.
  EXPECT_EQ(keys("con\t", "config "), "config ");  // the echo of "con", then "fig "
  EXPECT_EQ(keys("sh\t", "show "), "show ");
  EXPECT_EQ(keys("al\t", "alarm "), "alarm ");
  std::string out = keys("\r", "rgbdmon> ");
  EXPECT_TRUE(has(out, "alarm.dh_limit_mm = 5\r\nalarm.significance = 0.05\r\n")) << out;
  // Two tabs where nothing is shared: the candidates, then the prompt and the line again.
  out = keys("help epoch \t", "rgbdmon> help epoch ");
  EXPECT_TRUE(has(out, "\r\ncancel  list  run  show\r\nrgbdmon> help epoch ")) << out;
  out = keys("sh\t\r", "rgbdmon> ");
  EXPECT_TRUE(has(out, "usage: epoch show N")) << out;
  // A config key: "config set alarm.d" + Tab is the whole key.
  out = keys("\x15" "config set alarm.d\t", "limit_mm ");
  EXPECT_TRUE(has(out, "config set alarm.dh_limit_mm ")) << out;
  out = keys("\x03", "rgbdmon> ");  // Ctrl-C: the line is gone
  EXPECT_TRUE(has(out, "^C\r\n")) << out;
  // History: Up brings back "epoch list 1", the cursor keys edit it into "epoch list 2300".
  out = keys("epoch list 1\r", "rgbdmon> ");
  EXPECT_TRUE(has(out, "       4  2026-06-01T10:00:00Z")) << out;
  out = keys("\x1b[A", "epoch list 1");
  out = keys("\x1b[D2\x1b[C\x7f\x1b[H\x1b[F300\r", "rgbdmon> ");  // Left, 2, Right, Backspace, Home, End, 300
  EXPECT_TRUE(has(out, "error: '2300' is not a count (a number 1 .. 200)")) << out;
  out = keys("\x1b[A\x1b[A\r", "rgbdmon> ");  // two back: "epoch list 1" again
  EXPECT_TRUE(has(out, "       4  2026-06-01T10:00:00Z")) << out;
  // Ctrl-W and Ctrl-A/E: "status" from "epoch status".
  out = keys("epoch xyz\x17\x01\x1b[3~\x1b[3~\x1b[3~\x1b[3~\x1b[3~\x1b[3~\x05status\r", "rgbdmon> ");
  EXPECT_TRUE(has(out, "  appliance           pty-test\r\n")) << out;
  // The PIN is neither echoed nor kept in the history.
  out = keys("login 2468\r", "rgbdmon# ");
  EXPECT_TRUE(has(out, "login ****\r\nlogged in\r\n")) << out;
  out = keys("\x1b[A", "status");
  EXPECT_FALSE(has(out, "2468")) << out;
}
