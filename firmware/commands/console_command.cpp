// rgbdmon console: the technicians' serial console.
//   --tty PATH     serve the console on a terminal (serial line or pseudo-terminal)
//   --attach SOCK  attach this terminal to a running appliance's console socket
//   --set-pin      set the PIN (read from stdin) that unlocks configuration changes
#include <signal.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "core/common/cli_args.hpp"
#include "firmware/commands/board_path.hpp"
#include "firmware/commands/clock_text.hpp"
#include "firmware/commands/commands.hpp"
#include "firmware/console/attach_client.hpp"
#include "firmware/console/config_editor.hpp"
#include "firmware/console/console_server.hpp"
#include "firmware/console/offline_control.hpp"
#include "firmware/console/pin_file.hpp"
#include "firmware/console/pin_store.hpp"
#include "hal/clock/rtc_wake_alarm.hpp"

namespace firmware::commands {

namespace {

namespace fs = std::filesystem;
using namespace firmware::console;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

int error(const std::string& what) {
  std::fprintf(stderr, "rgbdmon console: %s\n", what.c_str());
  return 2;
}

// Reads the PIN from stdin without echo when it is a terminal (twice, to confirm).
int set_pin(const fs::path& file) {
  const bool tty = ::isatty(0);
  termios saved{};
  if (tty) {
    ::tcgetattr(0, &saved);
    termios t = saved;
    t.c_lflag &= ~tcflag_t(ECHO);
    ::tcsetattr(0, TCSANOW, &t);
  }
  std::string pin, again;
  if (tty) std::fprintf(stderr, "new console PIN (4 to 12 digits): ");
  std::getline(std::cin, pin);
  if (tty) {
    std::fprintf(stderr, "\nagain: ");
    std::getline(std::cin, again);
    std::fprintf(stderr, "\n");
    ::tcsetattr(0, TCSANOW, &saved);
    if (again != pin) return error("the two PINs differ; nothing changed");
  }
  std::error_code ec;
  if (file.has_parent_path()) fs::create_directories(file.parent_path(), ec);
  if (ec) return error(file.parent_path().string() + ": cannot create: " + ec.message());
  if (auto st = write_pin_file(file, pin); !st) return error(st.message());
  std::printf("PIN set in %s (mode 0600)\n", file.c_str());
  return 0;
}

}  // namespace

int console_main(int argc, char** argv) {
  const std::vector<core::OptionSpec> specs = {
      {"tty", true, "serve the console on this terminal (e.g. /dev/ttyS0, /dev/pts/3)", "PATH"},
      {"attach", true, "attach to a running appliance's console socket", "SOCKET"},
      {"config", true, "the site configuration file (docs/config.md)", "FILE"},
      {"board", true, kBoardOptionHelp, "NAME|FILE"},
      {"data", true, "the data directory (default: [appliance] data_dir)", "DIR"},
      {"socket", true, "also serve the console on this UNIX socket", "PATH"},
      {"set-pin", false, "set the console PIN (read from stdin) in [console] pin_file"},
  };
  auto args = core::CliArgs::parse(argc, argv, 2, specs, 0);
  if (!args) return error(args.message());
  if (args->help() || argc < 3) {
    std::printf("%s", core::CliArgs::usage("console", "(--tty PATH | --attach SOCKET | --set-pin) --config FILE",
                                           "The technicians' console: a line-based command set on a serial line "
                                           "or attached\nto the running appliance. Type 'help' in it.",
                                           specs)
                          .c_str());
    return args->help() ? 0 : 2;
  }
  if (auto sock = args->get("attach")) return attach_console(*sock);

  const auto config_file = args->get("config");
  if (!config_file) return error("--config FILE is required");
  ConfigEditor config;
  const auto board = args->get("board");
  if (auto st = config.load(board ? find_board_file(*board) : fs::path(), *config_file); !st) return error(st.message());
  const auto& cfg = config.config();
  if (args->has("set-pin")) return set_pin(cfg.console.pin_file);
  const auto tty = args->get("tty");
  const auto socket = args->get("socket");
  if (!tty && !socket) return error("nothing to serve: give --tty PATH (or --socket PATH)");

  const fs::path data = args->get("data").value_or(cfg.data_dir);
  std::error_code ec;
  fs::create_directories(data, ec);
  if (ec) return error(data.string() + ": cannot create the data directory: " + ec.message());
  storage::Storage db;
  if (auto st = db.open(data / storage::Storage::kFileName); !st) return error(st.message());
  storage::RawRing ring;
  const std::uint64_t quota = std::uint64_t(cfg.raw_quota_mb) << 20;
  if (auto st = ring.open(data / "raw", quota, size_t(cfg.raw_quota_mb) + 16); !st) return error(st.message());
  auto ref = db.reference();
  if (ref && *ref == 0 && cfg.reference_epoch > 0 && db.set_reference(cfg.reference_epoch)) ref = cfg.reference_epoch;
  if (ref) ring.protect(*ref);

  std::string pin_problem;
  auto pin = read_pin_file(cfg.console.pin_file);
  if (!pin) pin_problem = pin.message();
  else if (!*pin) pin_problem = "no PIN was set at installation (rgbdmon console --set-pin)";
  PinStore pin_store(cfg.console.pin_file, pin ? std::move(*pin) : std::nullopt);
  core::console::PinGuard guard(pin_store.verifier(), int(cfg.console.pin_attempts), cfg.console.pin_lockout_s * 1000,
                                steady_ms);
  // Between wakes (the BeagleBone's one-shot epochs) the device commands say when the next
  // wake is: the RTC wake alarm that the last `rgbdmon run --once` set ([rtc] wakealarm).
  OfflineControl control([&cfg]() -> std::string {
    if (cfg.rtc.wakealarm.empty() || cfg.rtc.wakealarm == "none") return "";
    auto t = hal::clock::RtcWakeAlarm(cfg.rtc.wakealarm).get();
    return t && *t > std::int64_t(std::time(nullptr)) ? std::string(core::iso_utc(*t).text) : "";  // a past one has fired
  }, data);
  ConsoleServices services{config, db, &ring, control, guard, pin_problem, now_iso};
  ConsoleServer server(services);
  if (tty)
    if (auto st = server.open_tty(*tty); !st) return error(st.message());
  if (socket)
    if (auto st = server.listen(*socket); !st) return error(st.message());
  if (!pin_problem.empty()) std::fprintf(stderr, "rgbdmon console: warning: %s\n", pin_problem.c_str());

  struct sigaction sa{};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
  while (!g_stop && server.active()) server.poll_once(200);
  return 0;
}

}  // namespace firmware::commands
