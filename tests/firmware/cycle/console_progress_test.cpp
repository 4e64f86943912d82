// Issue #15 item 1, "Done means": a console session on a pseudo-terminal drives the epoch
// cycle on the simulated board (real GeoCOM/Modbus drivers over ptys) through the console
// server, wired as rgbdmon run wires them (the cycle's progress hook -> ConsoleServer::
// progress, between the steps -> poll_measuring), all in one thread as on the appliance.
// A second session over the UNIX socket watches. Progress lines appear while the scan
// (the import wait) and the processing run; Ctrl-C in the session of `epoch run` and
// `epoch cancel` from the other session cancel the epoch (stored as cancelled) and the
// next epoch runs.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <vector>
#include <thread>

#include "board/sim/sim_board.hpp"
#include "firmware/config/board_mapping.hpp"
#include "firmware/console/console_server.hpp"
#include "firmware/cycle/epoch_cycle.hpp"
#include "tests/firmware/console/console_site.hpp"
#include "tests/firmware/cycle/sim_config.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace firmware;
using Clock = std::chrono::steady_clock;

// The console's own settings (the session reads its id and line length from here).
const char* kSections = "[appliance]\nid = progress-test\ndata_dir = DATA\n[station]\npoint = CP1 10 25 1.5\n";

bool has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

// Reads `fd` until `until` is in what came (or 20 s passed, generous for qemu).
std::string read_until(int fd, const std::string& until, std::string* got_so_far = nullptr) {
  std::string got = got_so_far ? *got_so_far : std::string();
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  while (!has(got, until) && Clock::now() < deadline) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    char buf[4096];
    const ssize_t r = ::read(fd, buf, sizeof buf);
    if (r <= 0) break;
    got.append(buf, size_t(r));
  }
  EXPECT_TRUE(has(got, until)) << "waited for: " << until << "\ngot: " << got;
  if (got_so_far) *got_so_far = got;
  return got;
}

// Reads what is there already (an earlier epoch's lines), waiting for nothing more.
void drain(int fd) {
  char buf[4096];
  for (pollfd p{fd, POLLIN, 0}; ::poll(&p, 1, 100) > 0 && ::read(fd, buf, sizeof buf) > 0;) p.revents = 0;
}

// Reads until `marker` and the prompt after it.
std::string reply(int fd, const std::string& marker, std::string got = {}) {
  read_until(fd, marker, &got);
  const size_t at = got.find(marker);
  if (at != std::string::npos && got.find("rgbdmon> ", at) == std::string::npos) {
    std::string rest = got.substr(at);
    read_until(fd, "rgbdmon> ", &rest);
    got = got.substr(0, at) + rest;
  }
  return got;
}

// The step named in "cancelling the epoch in step STEP" (up to ':' or the line's end).
std::string cancelled_step(const std::string& got) {
  const std::string key = "cancelling the epoch in step ";
  const size_t at = got.find(key);
  if (at == std::string::npos) return "?";
  const size_t from = at + key.size();
  return got.substr(from, got.find_first_of(":\r", from) - from);
}

void send(int fd, const std::string& bytes) { ASSERT_EQ(::write(fd, bytes.data(), bytes.size()), ssize_t(bytes.size())); }

struct Rig {
  rgbdmon_test::TempDir tmp;
  fs::path data{tmp.file("data")};
  firmware::config::Config cfg = rgbdmon_test::small_sim_config("progress-test");
  storage::Storage db;
  storage::RawRing ring;
  std::unique_ptr<board::sim::SimBoard> board;
  std::unique_ptr<cycle::EpochCycle> cycle;
  console::ConfigEditor config;
  std::unique_ptr<core::console::PinGuard> guard;
  std::unique_ptr<console::ConsoleServices> services;
  std::unique_ptr<console::ConsoleServer> server;
  std::atomic<bool> stop{false};
  std::thread thread;
  int master = -1, attached = -1;

  explicit Rig(std::chrono::milliseconds progress = std::chrono::milliseconds(20)) {
    fs::create_directories(data);
    EXPECT_TRUE(db.open(data / "rgbdmon.db"));
    EXPECT_TRUE(ring.open(data / "raw", 64u << 20, 32));
    board::sim::SimBoardOptions opt;
    opt.loads_mm = {0, 2, 2, 2, 2};
    board = std::make_unique<board::sim::SimBoard>(firmware::config::board_settings(cfg), data,
                                                   rgbdmon_test::quick_board_options(opt));
    auto st = board->start();
    EXPECT_TRUE(st) << (st ? "" : st.message());
    cycle::CycleSettings s = rgbdmon_test::quick_cycle_settings();
    s.progress = progress;  // 1 s on the appliance: lines while a short sim step runs
    cycle = std::make_unique<cycle::EpochCycle>(cfg, board->devices(), db, ring, data, s);
    auto cs = cycle->start();
    EXPECT_TRUE(cs) << (cs ? "" : cs.message());

    std::ofstream(data / "site.conf") << rgbdmon_test::console_site(kSections, "line_max = 60\n", data.string());
    auto loaded = config.load("", data / "site.conf");
    EXPECT_TRUE(loaded) << (loaded ? "" : loaded.message());
    guard = std::make_unique<core::console::PinGuard>([](std::string_view) { return false; }, 3, 300000,
                                                      [] { return std::int64_t(0); });
    services.reset(new console::ConsoleServices{config, db, &ring, cycle->control(), *guard, "no PIN in this test",
                                                [] { return std::string("2026-06-01T12:00:00Z"); }});
    server = std::make_unique<console::ConsoleServer>(*services);
    // rgbdmon run's wiring (firmware/commands/run_command.cpp)
    cycle->set_between_steps([this] { server->poll_measuring(); });
    cycle->set_progress([this](const cycle::Progress& p) {
      char text[96];
      server->progress(cycle::format_progress(p, text, sizeof text));
    });
  }

  // Serves a pty session and the socket in a thread of its own (the cycle runs in it).
  void serve() {
    master = ::posix_openpt(O_RDWR | O_NOCTTY);
    ASSERT_GE(master, 0);
    ASSERT_EQ(::grantpt(master), 0);
    ASSERT_EQ(::unlockpt(master), 0);
    ASSERT_TRUE(server->open_tty(::ptsname(master)));
    const std::string socket = data.string() + "/console.sock";
    ASSERT_TRUE(server->listen(socket));
    thread = std::thread([this] { server->serve(stop, 20); });
    read_until(master, "rgbdmon> ");
    attached = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, socket.c_str(), sizeof addr.sun_path - 1);
    ASSERT_EQ(::connect(attached, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0) << std::strerror(errno);
    read_until(attached, "rgbdmon> ");
  }

  ~Rig() {
    stop = true;
    if (thread.joinable()) thread.join();
    if (attached >= 0) ::close(attached);
    server.reset();
    if (master >= 0) ::close(master);
  }
};

TEST(ConsoleProgress, EpochRunShowsTheScanAndProcessingAndCancelsFromEitherSession) {
  Rig r;
  ASSERT_EQ(r.cycle->run_epoch_now().record.status, "ok");  // the reference
  r.serve();

  // 1. epoch run: progress of the scan (the import wait) and of the processing, in this
  //    session plainly below the command line and in the attached one above its prompt;
  //    then the result.
  send(r.master, "epoch run\r");
  const std::string run = reply(r.master, "epoch 2 done:");
  const size_t echo = run.find("epoch run\r\n"), scan = run.find("\r\nimage and scan: "),
               process = run.find("\r\nprocess: ");
  EXPECT_NE(scan, std::string::npos) << run;
  EXPECT_NE(process, std::string::npos) << run;
  EXPECT_LT(echo, scan) << "the command line first:\n" << run;
  EXPECT_LT(scan, process) << run;
  EXPECT_LT(process, run.find("epoch 2 done: ok")) << "the lines come while the steps run:\n" << run;
  EXPECT_TRUE(has(run, " s elapsed")) << run;
  // the processing knows how far it got (features refined ...): every process line says it
  for (size_t at = run.find("\r\nprocess: "); at != std::string::npos; at = run.find("\r\nprocess: ", at + 1)) {
    const std::string line = run.substr(at + 2, run.find('\r', at + 2) - at - 2);
    EXPECT_TRUE(std::regex_match(line, std::regex("process: [0-9]+ s elapsed, [0-9]+ % done"))) << line;
  }
  const std::string watched = read_until(r.attached, "\r\x1b[Kprocess: ");
  EXPECT_TRUE(has(watched, "\r\x1b[Kimage and scan: ") && has(watched, " s elapsed\r\nrgbdmon> ")) << watched;

  // 2. Ctrl-C in the session of `epoch run` once the progress shows (the scan or the
  //    processing: wherever the ^C lands, that step stops and no later one runs).
  send(r.master, "epoch run\r");
  std::string got;
  read_until(r.master, "image and scan: ", &got);
  send(r.master, "\x03");
  got = reply(r.master, "epoch 3 done:", got);
  const std::string step3 = cancelled_step(got);
  EXPECT_TRUE(step3 == "image and scan" || step3 == "process") << got;
  EXPECT_TRUE(has(got, "^C cancelling the epoch in step " + step3 + "\r\n")) << got;
  EXPECT_TRUE(has(got, "epoch 3 done: cancelled (" + step3 + ": cancelled)")) << got;
  EXPECT_FALSE(has(got.substr(got.find("^C")), "elapsed")) << "no progress after the cancel:\n" << got;
  auto e3 = r.db.epoch(3);
  ASSERT_TRUE(e3);
  EXPECT_EQ(e3->status, "cancelled");
  EXPECT_EQ(e3->reason, step3 + ": cancelled");

  // 3. `epoch cancel` from the attached session while the pty's `epoch run` runs; a
  //    changing command there waits; status shows the step.
  drain(r.attached);
  std::string other;
  send(r.master, "epoch run\r");
  read_until(r.attached, " s elapsed", &other);
  send(r.attached, "config set alarm.dh_limit_mm 6\r");
  read_until(r.attached, "waits until the epoch being measured is done", &other);
  send(r.attached, "status\r");
  read_until(r.attached, "  time  ", &other);
  send(r.attached, "epoch cancel\r");
  read_until(r.attached, "it is stored as cancelled", &other);
  const std::string step4 = cancelled_step(other);
  EXPECT_TRUE(step4 == "image and scan" || step4 == "process") << other;
  // status shows the step it was answered in: the cancel's or, when the epoch moved on from
  // the image to the processing between the two commands, the one before it
  const bool status_scan = has(other, "  state               image and scan\r\n"),
             status_process = has(other, "  state               process\r\n");
  EXPECT_TRUE(status_scan || status_process) << other;
  if (step4 == "image and scan") {
    EXPECT_TRUE(status_scan) << other;
  }
  got = reply(r.master, "epoch 4 done:");
  EXPECT_TRUE(has(got, "epoch 4 done: cancelled (" + step4 + ": cancelled)")) << got;
  EXPECT_EQ(r.db.epoch(4)->status, "cancelled");
  EXPECT_DOUBLE_EQ(r.config.config().alarm_dh_limit_mm, 5.0) << "nothing changed while the epoch ran";

  // 4. The next epoch runs, and without an epoch there is nothing to cancel.
  send(r.master, "epoch run\r");
  got = reply(r.master, "epoch 5 done:");
  EXPECT_TRUE(has(got, "epoch 5 done: ok")) << got;
  EXPECT_TRUE(has(got, "\r\nprocess: ")) << got;
  EXPECT_EQ(r.db.epoch(5)->status, "ok");
  send(r.master, "epoch cancel\r");
  got = reply(r.master, "epoch cancel: ");
  EXPECT_TRUE(has(got, "epoch cancel: unavailable: no epoch is being measured")) << got;
}

// The fractions (issue 15: image blocks downloaded, scan points read, features refined),
// as the console gets them, on the sim rig with a 2 ms interval (the appliance's is 1 s):
// the image download's and the processing's lines say how far they got, each part's
// fraction rises and stays at most 100 %; the scan read of 40k points is too short here to
// be sure of a line (core/io's CloudProgress checks its fractions).
TEST(ConsoleProgress, FractionsOfTheImageScanAndProcessingRiseToAtMostAHundredPercent) {
  Rig r(std::chrono::milliseconds(2));
  std::vector<std::string> lines;
  lines.reserve(20000);
  r.cycle->set_progress([&lines](const cycle::Progress& p) {
    char text[96];
    if (lines.size() < lines.capacity()) lines.emplace_back(cycle::format_progress(p, text, sizeof text));
  });
  for (int epoch = 1; epoch <= 2; ++epoch) {  // the reference (set_reference), then a comparison
    lines.clear();
    const auto& e = r.cycle->run_epoch_now();
    ASSERT_EQ(e.record.status, "ok") << e.record.reason;
    const std::regex form("(image and scan|process): [0-9]+ s elapsed(, (image |scan )?([0-9]+) % done)?");
    std::map<std::string, int> count;  // per step and part
    std::string part_before;
    int last = -1;
    for (const auto& line : lines) {
      std::smatch m;
      ASSERT_TRUE(std::regex_match(line, m, form)) << line;
      if (!m[4].matched) {
        EXPECT_NE(m[1], "process") << "a process line without its fraction: " << line;
        part_before.clear();
        continue;
      }
      const std::string part = m[1].str() + "/" + m[3].str();
      const int pct = std::stoi(m[4]);
      EXPECT_LE(pct, 100) << line;
      if (part == part_before) {
        EXPECT_GE(pct, last) << "falls: " << line;
      }
      part_before = part;
      last = pct;
      ++count[part];
    }
    const int image = count["image and scan/image "], process = count["process/"];
    std::printf("epoch %d: %zu lines, %d with the image's fraction, %d the scan's, %d the processing's\n", epoch,
                lines.size(), image, count["image and scan/scan "], process);
    EXPECT_GE(image, 1) << "epoch " << epoch;
    EXPECT_GE(process, 5) << "epoch " << epoch;
  }
}

// On its schedule (the owner's loop, no session's command): the attached session sees the
// progress and cancels with `epoch cancel`.
TEST(ConsoleProgress, ScheduledEpochIsWatchedAndCancelledFromAnAttachedSession) {
  Rig r;
  ASSERT_EQ(r.cycle->run_epoch_now().record.status, "ok");
  r.serve();
  std::string other;
  std::atomic<bool> done{false};
  // The owner's loop lets the console thread go: the cycle runs here, the server is
  // polled from its hooks only (as in rgbdmon run), so the serving thread stops first.
  r.stop = true;
  r.thread.join();
  std::thread cycle_thread([&] {
    r.cycle->sleep_until_next();
    const auto& e = r.cycle->run_epoch_now();
    EXPECT_EQ(e.record.status, "cancelled");
    done = true;
  });
  read_until(r.attached, "\r\x1b[Kimage and scan: ", &other);
  send(r.attached, "epoch cancel\r");
  read_until(r.attached, "it is stored as cancelled", &other);
  const std::string step = cancelled_step(other);
  cycle_thread.join();
  EXPECT_TRUE(done.load());
  EXPECT_TRUE(step == "image and scan" || step == "process") << other;
  EXPECT_EQ(r.db.epoch(2)->reason, step + ": cancelled");
  EXPECT_EQ(r.db.epoch(2)->status, "cancelled");
}

}  // namespace
