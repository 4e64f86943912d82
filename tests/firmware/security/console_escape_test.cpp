// No shell escapes from the console: shell syntax typed at the console (`!sh`, `$(..)`,
// backticks, `;`, `|`, `&&`, redirections, in command names and in arguments, logged in or
// not) never runs anything: each line is an error or is taken literally, and the marker
// file the injected commands would create never appears. And no source of the product
// (core, hal, firmware) calls system(), popen(), fork() or an exec function at all.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "firmware/console/console_session.hpp"
#include "firmware/console/pin_file.hpp"
#include "firmware/console/pin_store.hpp"
#include "temp_dir.hpp"
#include "tests/firmware/console/console_site.hpp"

using namespace firmware::console;
using namespace firmware;
namespace fs = std::filesystem;

namespace {

class NullControl final : public ApplianceControl {
 public:
  ApplianceStatus status() override {
    ApplianceStatus s;
    s.state = "sleeping";
    return s;
  }
  core::Result<EpochOutcome, ControlError> run_epoch() override { return core::fail(ControlError::Busy, "test"); }
  core::Result<std::vector<LvdtValue>, ControlError> read_lvdt() override { return std::vector<LvdtValue>{}; }
  core::Result<InstrumentInfo, ControlError> ping_instrument() override {
    return core::fail(ControlError::Timeout, "test");
  }
  core::Result<StationCheckReport, ControlError> check_station() override { return StationCheckReport{}; }
  std::vector<SelfTestItem> self_test() override { return {}; }
  void reference_changed(std::int64_t) override {}
  void config_changed(const firmware::config::Config&) override {}
};

const char* kSections = "[appliance]\nid = escape-test\ndata_dir = DATA\n[station]\npoint = CP1 1 2 3\n";
const char* kConsoleKeys = "pin_attempts = 10\npin_lockout_s = 5\nline_max = 200\n";

}  // namespace

TEST(ConsoleEscapes, ShellSyntaxNeverRunsAnything) {
  TempDir dir("console-escape");
  const fs::path site = dir.path / "rgbdmon.conf";
  std::ofstream(site) << rgbdmon_test::console_site(kSections, kConsoleKeys, dir.path.string());
  ConfigEditor config;
  auto loaded = config.load("", site);
  ASSERT_TRUE(loaded) << loaded.message();
  storage::Storage db;
  ASSERT_TRUE(db.open(dir.path / storage::Storage::kFileName));
  ASSERT_TRUE(db.add_epoch({0, "2026-06-01T10:00:00Z", "ok", "", 10, 0.1, 0.4, 3.8, false, false}));
  ASSERT_TRUE(write_pin_file(config.config().console.pin_file, "2468", 1000));  // few rounds: fast under qemu
  auto pin = read_pin_file(config.config().console.pin_file);
  ASSERT_TRUE(pin && *pin);
  PinStore pin_store(config.config().console.pin_file, std::move(*pin));
  std::int64_t now = 0;
  core::console::PinGuard guard(pin_store.verifier(), 10, 5000, [&] { return now; });
  NullControl control;
  ConsoleServices services{config, db, nullptr, control, guard, "", [] { return std::string("2026-06-01T12:00:00Z"); }};
  ConsoleSession session(services);
  std::string out;
  session.start(out);

  const fs::path mark = dir.path / "pwned";
  const std::string t = "touch " + mark.string();
  const std::vector<std::string> lines = {
      "!sh", "!" + t, "sh", "/bin/sh -c '" + t + "'", "exec " + t, "$(" + t + ")", "`" + t + "`",
      "help; " + t, "status;" + t, "status && " + t, "status || " + t, "status | sh", "status > " + mark.string(),
      "status & " + t, "epoch show $(" + t + ")", "epoch show `" + t + "`", "epoch show 1;" + t,
      "epoch list 5 | sh", "log $(" + t + ")", "help `" + t + "`", "lvdt read; " + t,
      "\x1b]0;$(" + t + ")\x07", "config show $(" + t + ")",
      "config set alarm.dh_limit_mm $(" + t + ")", "config set appliance.id `" + t + "`",
      "config set appliance.schedule_interval_s 60;" + t, "config set appliance.id x;sh",
      "config set appliance.id a/+/#", "config set appliance.id $(id)", "reference set 1;" + t, "login 2468;" + t,
  };
  auto run_all = [&](bool logged_in) {
    for (const auto& l : lines) {
      out.clear();
      session.feed(l + "\r", out);
      SCOPED_TRACE((logged_in ? "logged in: " : "logged out: ") + l);
      EXPECT_FALSE(fs::exists(mark)) << out;
      EXPECT_FALSE(session.closed()) << out;
      // every such line is refused, or (a value) is stored literally and never expanded
      bool refused = false;
      for (const char* w : {"rror", "unknown", "not ", "refused", "usage", "login", "wrong", "PIN", "argument"})
        refused = refused || out.find(w) != std::string::npos;
      if (!refused) ADD_FAILURE() << "accepted: " << out;
    }
  };
  run_all(false);
  out.clear();
  session.feed("login 2468\r", out);
  ASSERT_TRUE(session.logged_in()) << out;
  run_all(true);
  EXPECT_FALSE(fs::exists(mark));
  // an appliance id goes into MQTT topics and client ids: only a plain name, the field named
  out.clear();
  session.feed("config set appliance.id x;sh\r", out);
  EXPECT_NE(out.find("[appliance] id = 'x;sh': a character that is not allowed"), std::string::npos) << out;
  EXPECT_EQ(config.config().appliance_id, "escape-test");
  // the site file holds no injected value
  std::ifstream in(site);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str().find("touch"), std::string::npos) << s.str();
}

TEST(ConsoleEscapes, NoProductSourceRunsAProcess) {
  const std::regex call(R"(\b(system|popen|fork|vfork|execl|execlp|execle|execv|execvp|execvpe|execve|posix_spawnp?)\s*\()");
  int files = 0;
  for (const char* top : {"core", "hal", "firmware"})
    for (const auto& f : fs::recursive_directory_iterator(fs::path(RGBDMON_SOURCE_DIR) / top)) {
      const auto ext = f.path().extension();
      if (ext != ".cpp" && ext != ".hpp") continue;
      // A device component's tests (hal/<device>/test/) are not product source: the LVDT's
      // start a pymodbus peer with fork and exec.
      if (f.path().parent_path().filename() == "test") continue;
      ++files;
      std::ifstream in(f.path());
      int n = 0;
      for (std::string line; std::getline(in, line);) {
        ++n;
        const size_t comment = line.find("//");
        const std::string code = comment == std::string::npos ? line : line.substr(0, comment);
        EXPECT_FALSE(std::regex_search(code, call)) << f.path() << ":" << n << ": " << line;
        EXPECT_EQ(code.find("/bin/sh"), std::string::npos) << f.path() << ":" << n << ": " << line;
      }
    }
  EXPECT_GT(files, 100);
}
