// The console's `status` on the sim rig (issue 15 item 3): a ConsoleSession on the epoch
// cycle's CycleControl, with an uplink whose broker cannot be reached. Every field is there,
// on one line of at most 80 columns, and says what the rig is: the outbox holds the first
// epoch's records, nothing was delivered, the sim clock is "simulated", no watchdog, no supply ADC.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "board/sim/sim_board.hpp"
#include "firmware/config/board_mapping.hpp"
#include "firmware/console/console_session.hpp"
#include "firmware/console/version_text.hpp"
#include "firmware/cycle/epoch_cycle.hpp"
#include "firmware/uplink/outbox.hpp"
#include "firmware/uplink/uplink.hpp"
#include "firmware/version.hpp"
#include "tests/firmware/cycle/no_broker.hpp"
#include "tests/firmware/cycle/sim_config.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace firmware;

// The keys of `status`, in their order.
const char* const kFields[] = {"appliance",     "version",      "state",     "uptime",   "time",
                               "clock",         "last epoch",   "next epoch", "schedule", "reference epoch",
                               "epochs stored", "station check", "alarm",    "uplink",   "outbox",
                               "last delivery", "disk free",    "raw ring",  "watchdog", "supply",
                               "login"};

// The value of field `key` ("  key<spaces>value" with the value at column 22), "" = absent.
std::string field(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.size() > 22 && line.compare(0, 2 + key.size(), "  " + key) == 0 && line[2 + key.size()] == ' ')
      return line.substr(22);
  }
  return "";
}

struct StatusRig {
  rgbdmon_test::TempDir tmp;
  fs::path data = tmp.file("data");
  firmware::config::Config cfg = rgbdmon_test::small_sim_config("status-rig");
  storage::Storage db;
  storage::RawRing ring;
  std::unique_ptr<board::sim::SimBoard> board;
  rgbdmon_test::NoBroker channel;
  uplink::Outbox outbox;
  std::unique_ptr<uplink::MqttSession> session;
  std::unique_ptr<uplink::Uplink> link;
  std::unique_ptr<cycle::EpochCycle> cycle;
  console::ConfigEditor config;
  core::console::PinGuard guard{{}, 3, 300000, [] { return std::int64_t(0); }};
  std::unique_ptr<console::ConsoleServices> services;

  StatusRig() {
    fs::create_directories(data);
    EXPECT_TRUE(db.open(data / "rgbdmon.db"));
    EXPECT_TRUE(ring.open(data / "raw", 64u << 20, 32));
    EXPECT_TRUE(outbox.open(db.handle(), db.file().string()));
    session = std::make_unique<uplink::MqttSession>(channel, uplink::SessionConfig{"status-rig", "broker.invalid", 8883});
    link = std::make_unique<uplink::Uplink>(outbox, *session, uplink::UplinkConfig{});
    board::sim::SimBoardOptions opt;
    opt.scan_points = 40000;
    board = std::make_unique<board::sim::SimBoard>(firmware::config::board_settings(cfg), data, opt);
    auto st = board->start();
    EXPECT_TRUE(st) << (st ? "" : st.message());
    cycle::CycleDevices devices = board->devices();
    devices.uplink = link.get();
    cycle::CycleSettings s;
    s.reports = false;
    s.power_settle = std::chrono::milliseconds(10);
    cycle = std::make_unique<cycle::EpochCycle>(cfg, devices, db, ring, data, s);
    auto cs = cycle->start();
    EXPECT_TRUE(cs) << (cs ? "" : cs.message());
    // The console's view of the configuration: the site file of this rig.
    std::ofstream(tmp.file("rgbdmon.conf"))
        << "[appliance]\nid = status-rig\nschedule_interval_s = 3600\ndata_dir = " << data.string()
        << "\n[capacities]\nimage_width = 648\nimage_height = 486\nscan_points = 60000\nfeatures = 5000\n"
           "[instrument]\nprotocol = sim\npath = auto\n[lvdt]\nprotocol = sim\npath = auto\n"
           "[gpio]\nchip = sim\ninstrument_power = P\nsensor_power = S\nstatus_led = L\nalarm_out = A\nwake_in = W\n"
           "[console]\nline_max = 200\n";
    auto loaded = config.load("", tmp.file("rgbdmon.conf"));
    if (!loaded) ADD_FAILURE() << loaded.message();
    services.reset(new console::ConsoleServices{config, db, &ring, cycle->control(), guard, "no PIN (test)",
                                                [] { return std::string("2026-06-01T12:34:56Z"); }});
  }

  std::string status() {
    console::ConsoleSession s(*services);
    std::string out;
    s.start(out);
    out.clear();
    s.feed("status\r", out);
    return out;
  }
};

void expect_every_field_on_one_line(const std::string& text) {
  std::istringstream in(text);
  size_t fields = 0;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    EXPECT_LE(line.size(), 80u) << line;
    if (line.rfind("  ", 0) == 0 && line.size() > 2 && line[2] != ' ') ++fields;
    else if (line.rfind("  ", 0) == 0) ADD_FAILURE() << "a value went on to the next line: '" << line << "'";
  }
  EXPECT_EQ(fields, std::size(kFields)) << text;
  for (const char* key : kFields) EXPECT_NE(field(text, key), "") << key << " missing in\n" << text;
}

TEST(ConsoleStatus, SaysEverythingOnTheSimRig) {
  StatusRig rig;
  std::string s = rig.status();
  expect_every_field_on_one_line(s);
  EXPECT_EQ(field(s, "last epoch"), "none yet");
  EXPECT_EQ(field(s, "station check"), "none since start-up");
  EXPECT_EQ(field(s, "outbox"), "0 records waiting");

  const auto e = rig.cycle->run_epoch_now();
  ASSERT_EQ(e.record.status, "ok") << e.record.reason;
  s = rig.status();
  expect_every_field_on_one_line(s);
  EXPECT_EQ(field(s, "appliance"), "status-rig");
  EXPECT_EQ(field(s, "version"), std::string(kVersion) + " " + console::build_commit() + " (" + kBuild + ")");
  EXPECT_EQ(field(s, "state"), "sleeping");
  EXPECT_EQ(field(s, "uptime").find("system "), 0u) << s;
  EXPECT_NE(field(s, "uptime").find(", cycle 00:00:"), std::string::npos) << s;
  EXPECT_EQ(field(s, "clock"), "simulated");
  EXPECT_EQ(field(s, "last epoch"), "1, " + e.record.time + ", ok");
  EXPECT_EQ(field(s, "reference epoch"), "1");
  EXPECT_EQ(field(s, "epochs stored"), "1");
  EXPECT_EQ(field(s, "station check").find("ok, max "), 0u) << s;
  EXPECT_NE(field(s, "station check").find(" of 3.0 mm, 1970-01-01T00:00:"), std::string::npos) << s;
  EXPECT_EQ(field(s, "alarm"), "clear");
  // No broker and no service() yet: the reference epoch's summary and geometry wait.
  EXPECT_EQ(field(s, "uplink"), "ok");
  EXPECT_EQ(field(s, "outbox"), "2 records waiting");
  EXPECT_EQ(field(s, "last delivery"), "never");
  EXPECT_NE(field(s, "disk free").find(" GB ("), std::string::npos) << s;
  EXPECT_NE(field(s, "raw ring").find(" of 64 MB, 1 epochs"), std::string::npos) << s;
  EXPECT_EQ(field(s, "watchdog"), "none");
  EXPECT_EQ(field(s, "supply"), "none");
  EXPECT_EQ(field(s, "login"), "not logged in");

  // The wake's service() cannot reach the broker: the uplink says so, the records stay.
  ASSERT_FALSE(rig.link->service(1900000000000));
  s = rig.status();
  expect_every_field_on_one_line(s);
  EXPECT_EQ(field(s, "uplink"), "failing (1 in a row): broker.invalid: unreachable (test)") << s;
  EXPECT_EQ(field(s, "outbox"), "2 records waiting");
  EXPECT_EQ(field(s, "last delivery"), "never");
}

}  // namespace
