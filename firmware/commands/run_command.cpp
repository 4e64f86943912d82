// rgbdmon run --board NAME --config FILE [--data DIR] [--epochs N] [--once]: the appliance.
// Loads board/<NAME>/board.conf (or a board file; board_path.hpp) then the site file, opens
// storage and the raw ring, wires the board's devices, serves the console on [console]
// socket between the cycle's steps, and runs the epoch cycle on its schedule. The wiring is
// the board's (board/common/board.hpp): in the product a LinuxBoard (board/linux:
// libserialport, libgpiod, GeoCOM or bundle import, Modbus/ASCII LVDT, the real clock); in
// rgbdmon-sim also the SimBoard (board/sim) for [instrument] protocol = sim. A device that
// cannot be opened is one line naming it and exit status 1.
// Under systemd (Type=notify, $NOTIFY_SOCKET): READY=1 once the cycle and the console are
// up, STATUS=<step> as the cycle moves (its trace hook), WATCHDOG=1 beside the hardware
// watchdog (the board kicks both; every step kicks it too) and STOPPING=1 at the end.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <sstream>

#include "core/common/cli_args.hpp"
#include "firmware/commands/board_path.hpp"
#include "firmware/commands/clock_text.hpp"
#include "firmware/commands/commands.hpp"
#include "firmware/console/config_editor.hpp"
#include "firmware/console/console_server.hpp"
#include "firmware/console/pin_file.hpp"
#include "firmware/console/pin_store.hpp"
#include "firmware/config/board_mapping.hpp"
#include "board/linux/linux_board.hpp"
#include "firmware/cycle/epoch_cycle.hpp"
#include "firmware/uplink/outbox.hpp"
#include "firmware/uplink/uplink.hpp"
#include "hal/systemd/sd_notifier.hpp"
#include "hal/tls/mbedtls_channel.hpp"

namespace firmware::commands {

namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_stop{false};
std::atomic<cycle::EpochCycle*> g_cycle{nullptr};
// SIGTERM: stop after the running epoch; SIGINT (Ctrl-C) also cancels the running epoch
// (stored as cancelled). EpochCycle::cancel() is one atomic store.
void on_signal(int sig) {
  g_stop = true;
  if (sig == SIGINT)
    if (auto* c = g_cycle.load()) c->cancel();
}

int error(const std::string& what) {
  std::fprintf(stderr, "rgbdmon run: %s\n", what.c_str());
  return 1;
}

void print_epoch(const cycle::StoredEpoch& e) {
  const auto& r = e.record;
  auto num = [](const std::optional<double>& v, char* buf) {
    if (v) std::snprintf(buf, 16, "%9.3f", *v);
    else std::snprintf(buf, 16, "%9s", "-");
    return buf;
  };
  char a[16], b[16];
  std::printf("epoch %4lld  %-8s features %6lld  mean dh %s  max |dh| %9.3f  lvdt %s  significant beyond limit %5d  alarm %-3s%s%s\n",
              (long long)r.id, r.status.c_str(), (long long)r.features, num(r.mean_dh_mm, a), e.max_abs_dh_mm,
              num(r.lvdt_mm, b), e.significant, r.alarm ? "YES" : "no", e.reference ? "  (reference)" : "",
              r.reason.empty() ? "" : ("  " + r.reason).c_str());
  std::fflush(stdout);
}

}  // namespace

int run_main(int argc, char** argv) {
  return run_with_boards(argc, argv, {{}, [](const core::CliArgs&) {
                                        return core::Result<board::common::BoardMaker, core::ArgError>(
                                            board::linux::LinuxBoard::maker());
                                      }});
}

int run_with_boards(int argc, char** argv, const RunBoards& boards) {
  std::vector<core::OptionSpec> specs = {
      {"board", true, kBoardOptionHelp, "NAME|FILE"},
      {"config", true, "the site configuration file (docs/config.md)", "FILE"},
      {"data", true, "the data directory (default: [appliance] data_dir)", "DIR"},
      {"epochs", true, "stop after N epochs (default: run until SIGTERM)", "N"},
      {"once", false, "one epoch, then exit (a timer starts the next one)"},
  };
  specs.insert(specs.end(), boards.options.begin(), boards.options.end());
  auto args = core::CliArgs::parse(argc, argv, 2, specs, 0);
  if (!args) return error(args.message());
  if (args->help()) {
    std::printf("%s", core::CliArgs::usage("run", "--board NAME --config FILE [--data DIR] [--epochs N] [--once]",
                                           "The appliance: the epoch cycle on its schedule (power the instrument, "
                                           "station check,\nimage + scan, LVDT, process against the reference, "
                                           "alarm, storage, uplink), with the\nconsole served on [console] socket.",
                                           specs)
                          .c_str());
    return 0;
  }
  const auto board = args->get("board");
  const auto site = args->get("config");
  if (!board || !site) return error("--board NAME and --config FILE are required (see --help)");
  auto epochs = args->get_long("epochs", args->has("once") ? 1 : 0);
  if (!epochs || *epochs < 0) return error("--epochs must be a non-negative integer");
  auto maker = boards.maker(*args);
  if (!maker) return error(maker.message());
  hal::systemd::SdNotifier notifier;  // does nothing unless systemd started us
  if (auto st = notifier.open_from_environment(); !st) return error(st.message());

  console::ConfigEditor config;
  if (auto st = config.load(find_board_file(*board), *site); !st) return error(st.message());
  const auto& cfg = config.config();
  const fs::path data = args->get("data").value_or(cfg.data_dir);
  std::error_code ec;
  fs::create_directories(data, ec);
  if (ec) return error(data.string() + ": cannot create the data directory: " + ec.message());

  storage::Storage db;
  if (auto st = db.open(data / storage::Storage::kFileName); !st) return error(st.message());
  storage::RawRing ring;
  if (auto st = ring.open(data / "raw", std::uint64_t(cfg.raw_quota_mb) << 20, size_t(cfg.raw_quota_mb) + 16); !st)
    return error(st.message());

  // The board's devices.
  auto made = (*maker)(firmware::config::board_settings(cfg), data);
  if (!made) return error(made.message());
  board::common::Board& wiring = **made;
  if (notifier.watchdog_enabled()) wiring.add_service_watchdog(&notifier);
  if (auto st = wiring.start(); !st) return error(st.message());
  const bool simulated = wiring.simulated_clock();
  cycle::CycleDevices devices = wiring.devices();
  // The uplink, when [uplink] host is set: outbox in the same database, MQTT over mutual TLS.
  hal::tls::MbedtlsChannel channel;
  uplink::Outbox outbox;
  std::unique_ptr<uplink::MqttSession> session;
  std::unique_ptr<uplink::Uplink> link;
  if (!cfg.uplink.host.empty()) {
    if (auto st = channel.configure({cfg.uplink.ca, cfg.uplink.cert, cfg.uplink.key, ""}); !st) return error(st.message());
    if (auto st = outbox.open(db.handle(), db.file().string()); !st) return error(st.message());  // joins the epoch's transaction
    uplink::UplinkConfig uc;
    uc.window_start_min = cfg.uplink.window_start_min;
    uc.window_end_min = cfg.uplink.window_end_min;
    uc.max_points = size_t(cfg.capacities.features);
    uplink::SessionConfig sc{cfg.appliance_id, cfg.uplink.host, std::uint16_t(cfg.uplink.port)};
    sc.max_packet_bytes = uplink::Uplink::max_payload_bytes(uc) + 512;  // + header, topic
    sc.connect_timeout_ms = sc.ack_timeout_ms = int(cfg.cycle.uplink_ms);
    session = std::make_unique<uplink::MqttSession>(channel, sc);
    link = std::make_unique<uplink::Uplink>(outbox, *session, uc);
    devices.uplink = link.get();
  }
  const auto clock_zero = std::chrono::duration_cast<std::chrono::seconds>(devices.schedule_clock->now().time_since_epoch());
  cycle::EpochCycle cycle(cfg, std::move(devices), db, ring, data, cycle::cycle_settings(cfg));
  cycle.set_time_base(std::int64_t(std::time(nullptr)) - clock_zero.count());
  if (auto st = cycle.start(); !st) return error(st.message());

  // The console on the appliance's UNIX socket, served between the cycle's steps.
  std::string pin_problem;
  auto pin = console::read_pin_file(cfg.console.pin_file);
  if (!pin) pin_problem = pin.message();
  else if (!*pin) pin_problem = "no PIN was set at installation (rgbdmon console --set-pin)";
  console::PinStore pin_store(cfg.console.pin_file, pin ? std::move(*pin) : std::nullopt);
  core::console::PinGuard guard(pin_store.verifier(), int(cfg.console.pin_attempts), cfg.console.pin_lockout_s * 1000,
                                steady_ms);
  console::ConsoleServices services{config, db, &ring, cycle.control(), guard, pin_problem, now_iso};
  console::ConsoleServer server(services);
  const fs::path socket = args->has("data") ? data / fs::path(cfg.console.socket).filename() : fs::path(cfg.console.socket);
  if (auto st = server.listen(socket.string()); !st) std::fprintf(stderr, "rgbdmon run: console: %s\n", st.message().c_str());
  // Between the steps and in a long step's progress the sessions are served in the measuring
  // mode: they read, `epoch cancel` (or Ctrl-C during `epoch run`) cancels, changes wait.
  cycle.set_between_steps([&server] { server.poll_measuring(); });
  // RGBDMON_TRACE=1: the steps and the commits on stderr (the power-loss test's marks)
  const bool trace = std::getenv("RGBDMON_TRACE") != nullptr;
  // systemd: each step's name as STATUS= (and a watchdog kick); a failed send is reported once.
  bool notify_failed = false;
  const auto notify = [&notifier, &notify_failed](const char* text) {
    auto st = notifier.status(text);
    if (st) st = notifier.kick();
    if (!st && !notify_failed) std::fprintf(stderr, "rgbdmon run: systemd: %s\n", st.message().c_str());
    notify_failed = !st;
  };
  if (trace || notifier.enabled())
    cycle.set_trace([trace, &notify](const char* mark) {
      if (trace) std::fprintf(stderr, "rgbdmon trace: %s\n", mark);
      notify(mark);
    });
  // A long step's progress (at most once a second) in every console session, and on stderr
  // when it is a terminal.
  const bool progress_tty = isatty(STDERR_FILENO);
  cycle.set_progress([progress_tty, &server](const cycle::Progress& p) {
    char text[96];
    cycle::format_progress(p, text, sizeof text);
    if (progress_tty) std::fprintf(stderr, "rgbdmon run: %s\n", text);
    server.progress(text);
  });
  g_cycle = &cycle;

  struct sigaction sa{};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
  std::printf("rgbdmon run: board %s, data %s, console %s, every %lld s%s\n", board->c_str(), data.c_str(),
              socket.c_str(), (long long)cfg.schedule_interval_s, simulated ? " (simulated clock)" : "");
  std::int64_t next_due_s = std::int64_t(std::time(nullptr)) + cfg.schedule_interval_s;  // for the RTC
  if (notifier.enabled())
    if (auto st = notifier.ready(); !st) std::fprintf(stderr, "rgbdmon run: systemd: %s\n", st.message().c_str());
  for (std::int64_t n = 0; !g_stop && (*epochs == 0 || n < *epochs); ++n) {
    if (n > 0) {
      server.poll_once(200);  // the console's commands run while the cycle sleeps
      if (link && trace) std::fprintf(stderr, "rgbdmon trace: uplink\n");
      if (link)
        if (auto st = link->service(cycle.now_ms()); !st)
          std::fprintf(stderr, "rgbdmon run: uplink: %s\n", st.message().c_str());
      cycle.sleep_until_next();
    }
    next_due_s = std::int64_t(std::time(nullptr)) + cfg.schedule_interval_s;
    const cycle::StoredEpoch& done = cycle.run_epoch_now();
    print_epoch(done);
    if (notifier.enabled()) {
      char text[160];
      std::snprintf(text, sizeof text, "sleeping; epoch %lld %s%s, next in %lld s", (long long)done.record.id,
                    done.record.status.c_str(), done.record.alarm ? " ALARM" : "", (long long)cfg.schedule_interval_s);
      notify(text);
    }
  }
  g_cycle = nullptr;  // the cycle ends with this function
  // what the last epoch queued leaves before the appliance stops (or powers down)
  if (link && trace) std::fprintf(stderr, "rgbdmon trace: uplink\n");
  if (link)
    if (auto st = link->service(cycle.now_ms()); !st)
      std::fprintf(stderr, "rgbdmon run: uplink: %s (kept in the outbox)\n", st.message().c_str());
  std::printf("rgbdmon run: %lld epochs in %s (raw files in %s)\n", (long long)cycle.epochs_run(),
              db.file().c_str(), (data / "raw").c_str());
  if (notifier.enabled())
    if (auto st = notifier.stop(); !st) std::fprintf(stderr, "rgbdmon run: systemd: %s\n", st.message().c_str());
  // A board that sleeps after the run ([rtc] wakealarm): the RTC wakes it for the next epoch.
  if (!simulated && cfg.rtc.wakealarm != "none") {
    if (auto st = wiring.set_wake_alarm(next_due_s); !st) return error(st.message());
    std::printf("rgbdmon run: RTC wake alarm at %lld (%s)\n", (long long)next_due_s, cfg.rtc.wakealarm.c_str());
  }
  return 0;
}

}  // namespace firmware::commands
