// The real boards' wiring (LinuxBoard) on the host: the board file's devices are the
// simulated devices' pseudo-terminals, opened by the product's drivers (libserialport,
// with the test-only pty shim linked in; GeoCOM; Modbus), GPIO lines from a simulated chip
// handed in as the board's line opener, or absent ("none"); one epoch of the same
// EpochCycle runs through it. A device that is missing is one error naming it, in-process
// and as `rgbdmon run`'s exit status. The product binary has no simulator (nm), refuses
// the sim board, and rgbdmon-sim runs it. The
// watchdog and the RTC wake alarm are the real drivers on regular files standing in for
// /dev/watchdog and /sys/class/rtc/rtc0/wakealarm (no such devices on the host).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "firmware/cycle/epoch_cycle.hpp"
#include "firmware/config/board_mapping.hpp"
#include "board/linux/linux_board.hpp"
#include "hal/sim/test/small_epoch.hpp"
#include "hal/geocom/sim/sim_geocom_device.hpp"
#include "hal/gpio/sim/sim_gpio.hpp"
#include "hal/lvdt/sim/sim_lvdt.hpp"
#include "hal/systemd/sd_notifier.hpp"
#include "tests/firmware/cycle/sim_config.hpp"
#include "tests/support/notify_listener.hpp"
#include "tests/support/read_text.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace firmware;
using board::linux::LinuxBoard;

// The board's GPIO lines from a simulated chip instead of libgpiod.
LinuxBoard::LineOpener sim_lines(hal::gpio::sim::SimGpioChip& chip) {
  return [&chip](const std::string& name,
                 hal::gpio::Direction d) -> core::Result<std::unique_ptr<hal::gpio::GpioLine>, hal::device::DeviceError> {
    auto l = chip.line(name, d);
    if (!l) return l.error();
    return std::unique_ptr<hal::gpio::GpioLine>(std::make_unique<hal::gpio::sim::SimGpioLine>(std::move(*l)));
  };
}

firmware::config::Config board_config(const fs::path& dir) {
  firmware::config::Config c;
  c.appliance_id = "board-test";
  c.schedule_interval_s = 3600;
  c.raw_quota_mb = 64;
  c.station_tolerance_mm = 3.0;
  c.control_points = {{"CP1", 10.0, 25.0, 1.5}, {"CP2", -8.0, 24.0, 1.2}};
  c.alarm_dh_limit_mm = 5.0;
  c.alarm_significance = 0.05;
  c.capacities = {320, 240, 10000, 2000, 16};
  c.instrument = {"geocom", (dir / "geocom").string(), 115200, (dir / "import").string()};
  c.instrument.image = "export";  // the tests drop whole bundles (image included) by hand
  c.lvdt.protocol = "modbus";
  c.lvdt.path = (dir / "lvdt").string();
  c.lvdt.baud = 9600;
  c.lvdt.address = 1;
  c.lvdt.function = 3;
  c.lvdt.word_order = "msw_first";
  c.lvdt.scale = 1.0;
  c.gpio = {"gpiochip-test", "INSTR_PWR", "none", "none", "none", "none"};
  c.cycle = {5000, 0, 5000, 10000, 5000, 5000, 300, 60000, 10000, 1000};
  return c;
}

// The instrument's export of one epoch, already in the import directory.
void export_epoch(const fs::path& to) { ASSERT_TRUE(rgbdmon_test::write_small_epoch(to, 6000)); }

// The simulated instrument and LVDT behind ptys at <dir>/geocom and <dir>/lvdt.
struct Devices {
  hal::geocom::sim::SimGeoComDevice geocom;
  hal::lvdt::sim::SimModbusLvdt lvdt;
  Devices(const fs::path& dir, const firmware::config::Config& c)
      : geocom((dir / "geocom").string(), scene(c)), lvdt((dir / "lvdt").string(), hal::lvdt::sim::SimLvdtConfig{}) {
    EXPECT_TRUE(geocom.start());
    EXPECT_TRUE(lvdt.start());
  }
  static hal::geocom::sim::SimGeoComScene scene(const firmware::config::Config& c) {
    hal::geocom::sim::SimGeoComScene s;
    s.station = {0, 0, 0, 0};
    for (const auto& cp : c.control_points) s.targets.push_back({cp.x, cp.y, cp.h});
    return s;
  }
};

TEST(LinuxBoard, RunsTheEpochCycleOnTheBoardFilesDevices) {
  rgbdmon_test::TempDir tmp;
  const fs::path dir = tmp.file("dev"), data = tmp.file("data");
  fs::create_directories(dir / "import");
  fs::create_directories(data);
  const auto cfg = board_config(dir);
  Devices sim(dir, cfg);
  sim.lvdt.state().set(2.5);

  hal::gpio::sim::SimGpioChip chip({"INSTR_PWR"});
  LinuxBoard board(firmware::config::board_settings(cfg), data, sim_lines(chip));
  auto st = board.start();
  ASSERT_TRUE(st) << st.message();
  auto dev = board.devices();
  ASSERT_TRUE(dev.instrument && dev.lvdt_count == 1 && dev.lvdt[0].sensor && dev.instrument_power && dev.importer);
  EXPECT_EQ(dev.alarm_out, nullptr);  // "none"
  auto t = dev.instrument->ping();
  ASSERT_TRUE(t) << t.message();
  EXPECT_EQ(dev.lvdt[0].id, "LVDT1");
  auto mm = dev.lvdt[0].sensor->read();
  ASSERT_TRUE(mm) << mm.message();
  EXPECT_NEAR(mm->mm, 2.5, 1e-6);

  export_epoch(dir / "import" / "epoch-0001");

  storage::Storage db;
  ASSERT_TRUE(db.open(data / "rgbdmon.db"));
  storage::RawRing ring;
  ASSERT_TRUE(ring.open(data / "raw", 64u << 20, 32));
  cycle::CycleSettings settings = cycle::cycle_settings(cfg);
  settings.reports = false;
  cycle::EpochCycle epochs(cfg, dev, db, ring, data, settings);
  auto started = epochs.start();
  ASSERT_TRUE(started) << started.message();
  const auto& e = epochs.run_epoch_now();
  EXPECT_EQ(e.record.status, "ok") << e.record.reason;
  EXPECT_TRUE(e.reference);
  ASSERT_TRUE(e.record.lvdt_mm);
  EXPECT_NEAR(*e.record.lvdt_mm, 2.5, 1e-6);
  EXPECT_FALSE(fs::exists(dir / "import" / "epoch-0001"));  // taken
  auto n = db.epoch_count();
  ASSERT_TRUE(n);
  EXPECT_EQ(*n, 1);
}

// What the cycle does with the board's lines, in order ("sensor_power on", "lvdt read", ...).
struct Log {
  std::vector<std::string> lines;
  size_t find(const std::string& what, size_t from = 0) const {
    for (size_t i = from; i < lines.size(); ++i)
      if (lines[i] == what) return i;
    return lines.size();
  }
};

class RecordingLine final : public hal::gpio::GpioLine {
 public:
  RecordingLine(hal::gpio::GpioLine& inner, std::string name, Log& log) : inner_(inner), name_(std::move(name)), log_(log) {}
  core::Status<hal::gpio::DeviceError> set(bool v) override {
    log_.lines.push_back(name_ + (v ? " on" : " off"));
    return inner_.set(v);
  }
  core::Result<bool, hal::gpio::DeviceError> get() override { return inner_.get(); }

 private:
  hal::gpio::GpioLine& inner_;
  std::string name_;
  Log& log_;
};

class RecordingLvdt final : public hal::lvdt::DisplacementSensor {
 public:
  RecordingLvdt(hal::lvdt::DisplacementSensor& inner, Log& log) : inner_(inner), log_(log) {}
  core::Result<hal::lvdt::Displacement, hal::lvdt::SensorError> read() override {
    log_.lines.push_back("lvdt read");
    return inner_.read();
  }
  const std::string& device() const override { return inner_.device(); }

 private:
  hal::lvdt::DisplacementSensor& inner_;
  Log& log_;
};

// The product's wiring of several LVDTs: one ModbusLvdt per [lvdt] channel on one
// LibSerialPort line in the configured framing (8O1: a pty keeps PARODD, so the simulated
// bus answers only when the board really set it), each channel with its own id, slave,
// function, type and scale; protocol = ascii with more than one channel is refused naming
// the key.
TEST(LinuxBoard, WiresEveryLvdtChannelOnOneLine) {
  rgbdmon_test::TempDir tmp;
  const fs::path dir = tmp.file("dev"), data = tmp.file("data");
  fs::create_directories(dir / "import");
  fs::create_directories(data);
  auto cfg = board_config(dir);
  cfg.lvdt.framing = "8O1";
  rgbdmon_test::three_lvdt_channels(cfg.lvdt);
  cfg.lvdt.channels[2].type = "uint16";
  cfg.lvdt.channels[2].scale = 0.01;
  cfg.lvdt.channels[2].offset = -10;
  cfg.lvdt.channels[2].status_register = "no";
  hal::geocom::sim::SimGeoComDevice geocom((dir / "geocom").string(), Devices::scene(cfg));
  ASSERT_TRUE(geocom.start());
  std::array<hal::lvdt::sim::SimLvdtConfig, 3> channels{};
  channels[0] = {.slave = 1};
  channels[1] = {.slave = 2, .type = hal::lvdt::DataType::Int16, .scale = 0.001};
  channels[2] = {.slave = 3, .type = hal::lvdt::DataType::Uint16, .scale = 0.01, .offset = -10,
                 .status_register = false};
  hal::lvdt::sim::SimModbusLvdt bus((dir / "lvdt").string(), channels,
                               hal::lvdt::sim::SimLineFraming{hal::serial::Parity::Odd, 1});
  ASSERT_TRUE(bus.start());
  const double want[] = {1.25, -3.5, 2.75};
  for (size_t i = 0; i < 3; ++i) bus.state(i).set(want[i]);

  hal::gpio::sim::SimGpioChip chip({"INSTR_PWR"});
  {
    LinuxBoard board(firmware::config::board_settings(cfg), data, sim_lines(chip));
    auto st = board.start();
    ASSERT_TRUE(st) << st.message();
    auto dev = board.devices();
    ASSERT_EQ(dev.lvdt_count, 3u);
    for (size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(dev.lvdt[i].id, cfg.lvdt.channels[i].id);
      auto r = dev.lvdt[i].sensor->read();
      ASSERT_TRUE(r) << dev.lvdt[i].id << ": " << r.message();
      EXPECT_NEAR(r->mm, want[i], 1e-6) << dev.lvdt[i].id;
    }
    EXPECT_EQ(bus.framing_errors(), 0);
  }

  cfg.lvdt.protocol = "ascii";
  LinuxBoard ascii(firmware::config::board_settings(cfg), data, sim_lines(chip));
  auto refused = ascii.start();
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.message().find("[lvdt] channel: protocol = ascii reads one gauge per line, 3 channels"),
            std::string::npos)
      << refused.message();
}

TEST(LinuxBoard, OptionalLinesWatchdogAndRtcWakeAlarm) {
  rgbdmon_test::TempDir tmp;
  const fs::path dir = tmp.file("dev"), data = tmp.file("data");
  fs::create_directories(dir / "import");
  fs::create_directories(data);
  auto cfg = board_config(dir);
  cfg.gpio = {"gpiochip-test", "INSTR_PWR", "SENSOR_PWR", "STATUS_LED", "ALARM_OUT", "WAKE_IN"};
  cfg.lvdt.warmup_ms = 20;
  cfg.watchdog = {tmp.file("watchdog"), 8};
  cfg.rtc.wakealarm = tmp.file("wakealarm");
  std::ofstream(tmp.file("watchdog")).close();
  std::ofstream(tmp.file("wakealarm")).close();
  Devices sim(dir, cfg);
  sim.lvdt.state().set(1.25);
  {
    hal::gpio::sim::SimGpioChip sim_chip({"INSTR_PWR", "SENSOR_PWR", "STATUS_LED", "ALARM_OUT", "WAKE_IN"});
    auto* chip = &sim_chip;
    LinuxBoard board(firmware::config::board_settings(cfg), data, sim_lines(sim_chip));
    // systemd's watchdog (WatchdogSec=30) beside the board's: kicked wherever the board's is.
    rgbdmon_test::NotifyListener systemd(true);
    hal::systemd::SdNotifier service;
    ASSERT_TRUE(service.open(systemd.name(), 30000000));
    board.add_service_watchdog(&service);
    systemd.collect();
    auto st = board.start();
    ASSERT_TRUE(st) << st.message();
    auto dev = board.devices();
    ASSERT_TRUE(dev.alarm_out && dev.sensor_power && dev.status_led && dev.wake_in && dev.watchdog);
    for (const char* out : {"INSTR_PWR", "SENSOR_PWR", "STATUS_LED", "ALARM_OUT"}) EXPECT_FALSE(chip->level(out)) << out;
    EXPECT_FALSE(dev.wake_in->set(true));  // an input
    chip->drive("WAKE_IN", true);          // the technician's button
    EXPECT_EQ(dev.watchdog->timeout(), std::chrono::seconds(8));

    Log log;
    RecordingLine sensor(*dev.sensor_power, "sensor_power", log), led(*dev.status_led, "status_led", log);
    RecordingLvdt lvdt(*dev.lvdt[0].sensor, log);
    dev.sensor_power = &sensor;
    dev.status_led = &led;
    dev.lvdt[0].sensor = &lvdt;
    export_epoch(dir / "import" / "epoch-0001");
    storage::Storage db;
    ASSERT_TRUE(db.open(data / "rgbdmon.db"));
    storage::RawRing ring;
    ASSERT_TRUE(ring.open(data / "raw", 64u << 20, 32));
    cycle::CycleSettings settings = cycle::cycle_settings(cfg);
    settings.reports = false;
    cycle::EpochCycle epochs(cfg, dev, db, ring, data, settings);
    ASSERT_TRUE(epochs.start());
    std::vector<bool> led_during;  // the LED's level before each step after the wake
    epochs.set_between_steps([&] { led_during.push_back(chip->level("STATUS_LED")); });
    const auto& e = epochs.run_epoch_now();
    EXPECT_EQ(e.record.status, "ok") << e.record.reason;
    ASSERT_TRUE(e.record.lvdt_mm);
    EXPECT_NEAR(*e.record.lvdt_mm, 1.25, 1e-6);

    // LED on at the wake, off at power down; the sensor powered around its reading only.
    const size_t led_on = log.find("status_led on"), on = log.find("sensor_power on"), read = log.find("lvdt read");
    const size_t off = log.find("sensor_power off", read), led_off = log.find("status_led off");
    EXPECT_LT(led_on, on);
    EXPECT_LT(on, read);
    EXPECT_LT(read, off);
    EXPECT_LT(off, led_off);
    EXPECT_LT(led_off, log.lines.size());
    ASSERT_GE(led_during.size(), 3u);
    EXPECT_FALSE(led_during[0]);  // before the wake
    EXPECT_TRUE(led_during[1]);   // power on, after the wake
    for (const char* out : {"INSTR_PWR", "SENSOR_PWR", "STATUS_LED"}) EXPECT_FALSE(chip->level(out)) << out;

    std::vector<storage::EventRecord> events;
    ASSERT_TRUE(db.recent_events(20, events));
    EXPECT_TRUE(std::any_of(events.begin(), events.end(),
                            [](const auto& ev) { return ev.message == "wake: the wake input is active"; }));

    // One keep-alive before each of the 11 steps, more from the waits; no magic close yet.
    const std::string kicks = rgbdmon_test::read_text(tmp.file("watchdog"));
    EXPECT_GE(std::count(kicks.begin(), kicks.end(), 'k'), 11) << kicks;
    EXPECT_EQ(kicks.find('V'), std::string::npos);
    const auto notes = systemd.collected();  // each kick a WATCHDOG=1 too
    EXPECT_GE(notes.size(), 11u);
    for (const auto& m : notes) EXPECT_EQ(m, "WATCHDOG=1");

    ASSERT_TRUE(board.set_wake_alarm(1800003600));
    EXPECT_EQ(rgbdmon_test::read_text(tmp.file("wakealarm")), "1800003600\n");
  }
  const std::string bytes = rgbdmon_test::read_text(tmp.file("watchdog"));
  ASSERT_FALSE(bytes.empty());
  EXPECT_EQ(bytes.back(), 'V');  // the board's orderly end disarms it
}

TEST(LinuxBoard, MissingDevicesAreNamed) {
  rgbdmon_test::TempDir tmp;
  const fs::path dir = tmp.file("dev"), data = tmp.file("data");
  fs::create_directories(dir / "import");
  auto cfg = board_config(dir);
  {  // no instrument at the path
    LinuxBoard board(firmware::config::board_settings(cfg), data);
    auto st = board.start();
    ASSERT_FALSE(st);
    EXPECT_EQ(st.message().rfind("instrument: ", 0), 0u) << st.message();
    EXPECT_NE(st.message().find((dir / "geocom").string()), std::string::npos) << st.message();
  }
  Devices sim(dir, cfg);
  {  // a GPIO chip that is not there
    cfg.gpio.chip = "rgbdmon-no-such-chip";
    LinuxBoard board(firmware::config::board_settings(cfg), data);
    auto st = board.start();
    ASSERT_FALSE(st);
    EXPECT_EQ(st.message().rfind("gpio instrument_power: ", 0), 0u) << st.message();
    EXPECT_NE(st.message().find("rgbdmon-no-such-chip"), std::string::npos) << st.message();
  }
  {  // bundle import from a directory that is not mounted; all GPIO lines absent
    cfg.instrument = {"bundle", (dir / "usb-stick").string(), 115200, ""};
    cfg.gpio = {"gpiochip0", "none", "none", "none", "none", "none"};
    LinuxBoard board(firmware::config::board_settings(cfg), data);
    auto st = board.start();
    ASSERT_FALSE(st);
    EXPECT_NE(st.message().find((dir / "usb-stick").string() + ": import directory does not exist"), std::string::npos)
        << st.message();
    fs::create_directories(dir / "usb-stick");
    LinuxBoard again(firmware::config::board_settings(cfg), data);
    ASSERT_TRUE(again.start());
    auto dev = again.devices();
    EXPECT_FALSE(dev.instrument->capabilities().motorized);
    EXPECT_TRUE(dev.instrument->ping());
    EXPECT_TRUE(dev.instrument_power->set(true));  // absent: nothing to switch
    EXPECT_EQ(dev.watchdog, nullptr);
    EXPECT_TRUE(again.set_wake_alarm(1800000000));  // [rtc] wakealarm none: nothing to set
  }
  {  // a watchdog device that is not there
    cfg.watchdog = {(dir / "watchdog").string(), 30};
    LinuxBoard board(firmware::config::board_settings(cfg), data);
    auto st = board.start();
    ASSERT_FALSE(st);
    EXPECT_EQ(st.message().rfind("watchdog " + (dir / "watchdog").string() + ": open: ", 0), 0u) << st.message();
  }
}

TEST(LinuxBoard, RefusesTheSimulatedChip) {
  rgbdmon_test::TempDir tmp;
  const fs::path dir = tmp.file("dev"), data = tmp.file("data");
  auto cfg = board_config(dir);
  cfg.gpio.chip = "sim";
  LinuxBoard board(firmware::config::board_settings(cfg), data);
  auto st = board.start();
  ASSERT_FALSE(st);
  EXPECT_EQ(st.code(), hal::device::DeviceError::BadConfig);
  EXPECT_NE(st.message().find("rgbdmon-sim run --board sim"), std::string::npos) << st.message();
  auto made = LinuxBoard::maker()(firmware::config::board_settings(cfg), data);
  ASSERT_FALSE(made);
  EXPECT_NE(made.message().find("no simulator"), std::string::npos) << made.message();
}

// Output (stdout + stderr) and exit status of a command line (a shell command).
std::pair<std::string, int> shell(const std::string& line) {
  const std::string cmd = line + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return {"popen failed", -1};
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = ::pclose(p);
  return {out, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

std::pair<std::string, int> rgbdmon(const std::string& args) { return shell(RGBDMON_BINARY_DIR "/bin/rgbdmon " + args); }

// The shell's status when the built rgbdmon cannot run on this host: 127 not found, 126
// not executable (an aarch64 build whose tests run under qemu-aarch64: exec format error).
bool cannot_run(int rc) { return rc == 126 || rc == 127; }

TEST(BoardOption, RunAndConsoleFindTheBoardTheSameWay) {
  auto [run_help, rc1] = rgbdmon("run --help");
  if (cannot_run(rc1)) GTEST_SKIP() << "the built rgbdmon cannot run here: " << run_help;
  auto [console_help, rc2] = rgbdmon("console --help");
  EXPECT_EQ(rc1, 0);
  EXPECT_EQ(rc2, 0);
  const std::string text = "board NAME (board/<NAME>/board.conf in ./board, beside the binary";
  EXPECT_NE(run_help.find(text), std::string::npos) << run_help;
  EXPECT_NE(console_help.find(text), std::string::npos) << console_help;
  rgbdmon_test::TempDir tmp;
  const std::string site = tmp.file("site.conf");
  std::ofstream(site) << "[appliance]\nid = t\ndata_dir = " << tmp.file("data") << "\n";
  // a name that is nowhere: both name the same path
  auto [run_out, rc3] = rgbdmon("run --board no-such-board --config " + site + " --once");
  auto [console_out, rc4] = rgbdmon("console --board no-such-board --config " + site + " --tty /dev/null");
  EXPECT_EQ(rc3, 1);
  EXPECT_EQ(rc4, 2);  // the console's usage/config errors
  EXPECT_NE(run_out.find("board/no-such-board/board.conf"), std::string::npos) << run_out;
  EXPECT_NE(console_out.find("board/no-such-board/board.conf"), std::string::npos) << console_out;
  // a name that is in the checkout (found beside the binary from any directory)
  auto [sim_out, rc5] = rgbdmon("console --board sim --config " + site + " --tty " + tmp.file("no-tty"));
  EXPECT_NE(rc5, 0);
  EXPECT_EQ(sim_out.find("board.conf"), std::string::npos) << sim_out;  // the board file was found and read
  EXPECT_NE(sim_out.find(tmp.file("no-tty") + ": cannot open"), std::string::npos) << sim_out;
}

TEST(LinuxBoard, RunCommandExitsNonZeroWithOneLineNamingTheDevice) {
  rgbdmon_test::TempDir tmp;
  const fs::path board = tmp.file("board.conf"), site = tmp.file("site.conf");
  std::ofstream(board) << "[capacities]\nimage_width = 320\nimage_height = 240\nscan_points = 10000\nfeatures = 2000\n"
                          "[instrument]\nprotocol = geocom\npath = "
                       << tmp.file("ttyNOTHERE")
                       << "\n[lvdt]\nprotocol = modbus\npath = /dev/null\n"
                          "[gpio]\nchip = gpiochip0\ninstrument_power = PWR\nsensor_power = none\nstatus_led = none\n"
                          "alarm_out = none\nwake_in = none\n";
  std::ofstream(site) << "[appliance]\nid = t\ndata_dir = " << tmp.file("data") << "\n[console]\nsocket = "
                      << tmp.file("c.sock") << "\npin_file = " << tmp.file("pin") << "\n";
  auto [out, rc] = rgbdmon("run --board " + board.string() + " --config " + site.string() + " --once");
  if (cannot_run(rc)) GTEST_SKIP() << "the built rgbdmon cannot run here: " << out;
  EXPECT_EQ(rc, 1) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_EQ(out.rfind("rgbdmon run: instrument: ", 0), 0u) << out;
  EXPECT_NE(out.find(tmp.file("ttyNOTHERE")), std::string::npos) << out;
}

// The product carries no simulator: no symbol of the scene renderer (hal::sim), of a
// component's simulated side (hal::<device>::sim: serial, gpio, clock, lvdt, geocom) or of
// the sim board (board::sim), nor of any other namespace named sim; `simulate` and the sim
// board are rgbdmon-sim's.
TEST(ProductBinary, CarriesNoSimulator) {
  auto [version, rc] = rgbdmon("--version");
  if (cannot_run(rc)) GTEST_SKIP() << "the built rgbdmon cannot run here: " << version;
  auto [syms, nm_rc] = shell("nm -C --defined-only " RGBDMON_BINARY_DIR "/bin/rgbdmon");
  if (nm_rc != 0) GTEST_SKIP() << "nm cannot read the binary: " << syms.substr(0, 200);
  EXPECT_GT(std::count(syms.begin(), syms.end(), '\n'), 1000) << "not stripped: nm lists its symbols";
  for (const char* ns : {"hal::sim::", "hal::serial::sim::", "hal::gpio::sim::", "hal::clock::sim::",
                         "hal::lvdt::sim::", "hal::geocom::sim::", "board::sim::"})
    EXPECT_EQ(syms.find(ns), std::string::npos) << "bin/rgbdmon defines " << ns << " symbols";
  for (size_t at = syms.find("sim::"); at != std::string::npos; at = syms.find("sim::", at + 1)) {
    const char before = at == 0 ? ' ' : syms[at - 1];
    if (std::isalnum(static_cast<unsigned char>(before)) || before == '_') continue;  // e.g. "optim::"
    const size_t bol = syms.rfind('\n', at) + 1;
    ADD_FAILURE() << "bin/rgbdmon defines a sim symbol: " << syms.substr(bol, syms.find('\n', at) - bol);
  }
  auto [sim_syms, sim_rc] = shell("nm -C --defined-only " RGBDMON_BINARY_DIR "/bin/rgbdmon-sim");
  ASSERT_EQ(sim_rc, 0);
  for (const char* sym : {"hal::sim::Simulator", "board::sim::SimBoard", "hal::serial::sim::SimSerialDevice",
                          "hal::gpio::sim::SimGpioChip", "hal::lvdt::sim::SimModbusLvdt",
                          "hal::geocom::sim::SimGeoComDevice"})
    EXPECT_NE(sim_syms.find(sym), std::string::npos) << "bin/rgbdmon-sim lacks " << sym;

  auto [simulate, rc2] = rgbdmon("simulate --help");
  EXPECT_EQ(rc2, 2) << simulate;
  EXPECT_NE(simulate.find("unknown command 'simulate'"), std::string::npos) << simulate;
  rgbdmon_test::TempDir tmp;
  const std::string site = tmp.file("site.conf");
  std::ofstream(site) << "[appliance]\nid = t\ndata_dir = " << tmp.file("data") << "\n[console]\nsocket = "
                      << tmp.file("c.sock") << "\npin_file = " << tmp.file("pin") << "\n";
  auto [run, rc3] = rgbdmon("run --board sim --config " + site + " --once");
  EXPECT_EQ(rc3, 1) << run;
  EXPECT_EQ(std::count(run.begin(), run.end(), '\n'), 1) << run;
  EXPECT_NE(run.find("rgbdmon-sim run --board sim"), std::string::npos) << run;
  auto [sim_help, rc4] = shell(RGBDMON_BINARY_DIR "/bin/rgbdmon-sim --help");
  EXPECT_EQ(rc4, 0);
  for (const char* c : {"simulate", "run", "process", "console"}) EXPECT_NE(sim_help.find(c), std::string::npos) << c;
}

}  // namespace

// Issue 15 item 5: under systemd (Type=notify) `rgbdmon run` says READY=1 once started,
// the cycle's steps as STATUS= lines, WATCHDOG=1 (WatchdogSec=) and STOPPING=1 at the end,
// on the datagram socket NOTIFY_SOCKET names. One small simulated epoch (rgbdmon-sim; the
// same run command as the product's).
TEST(SystemdNotify, RunSendsReadyStatusWatchdogAndStopping) {
  auto [help, rc0] = shell(RGBDMON_BINARY_DIR "/bin/rgbdmon-sim run --help");
  if (cannot_run(rc0)) GTEST_SKIP() << "the built rgbdmon-sim cannot run here: " << help;
  rgbdmon_test::TempDir tmp;
  const fs::path site = tmp.file("site.conf"), data = tmp.file("data");
  fs::create_directories(data);
  std::ofstream(site) << "[appliance]\nid = notify-test\ndata_dir = data\nschedule_interval_s = 600\n"
                         "raw_quota_mb = 16\n[capacities]\nimage_width = 320\nimage_height = 240\n"
                         "scan_points = 20000\nfeatures = 2000\n[station]\ntolerance_mm = 3.0\n"
                         "point = CP1 10.000 25.000 1.500\npoint = CP2 -8.000 24.000 1.200\n"
                         "point = CP3 0.500 30.000 3.000\n[alarm]\ndh_limit_mm = 5.0\n[console]\n"
                         "pin_file = " << (data / "console.pin").string() << "\nsocket = /tmp/rgbdmon-notify-test-"
                      << ::getpid() << ".sock\n";
  rgbdmon_test::NotifyListener systemd(true);
  ASSERT_TRUE(systemd.ok());
  systemd.collect();
  auto [out, rc] = shell("cd " + tmp.file(".") + " && NOTIFY_SOCKET=" + systemd.name() +
                         " WATCHDOG_USEC=60000000 " RGBDMON_BINARY_DIR "/bin/rgbdmon-sim run --board sim --config " +
                         site.string() + " --data " + data.string() + " --once --loads 0");
  const std::vector<std::string> notes = systemd.collected();
  ASSERT_EQ(rc, 0) << out;
  ASSERT_GE(notes.size(), 4u) << out;
  const auto at = [&notes](const std::string& m) {
    return size_t(std::find(notes.begin(), notes.end(), m) - notes.begin());
  };
  std::string all;
  for (const auto& m : notes) all += m + "|";
  EXPECT_LT(at("READY=1"), at("STATUS=wake")) << all;  // ready before the first epoch
  for (const char* step : {"STATUS=power on", "STATUS=station check", "STATUS=image and scan", "STATUS=lvdt",
                           "STATUS=process", "STATUS=persist"})
    EXPECT_LT(at(step), notes.size()) << step << ": " << all;
  EXPECT_LT(at("STATUS=wake"), at("STATUS=persist")) << all;
  EXPECT_GE(std::count(notes.begin(), notes.end(), "WATCHDOG=1"), 5) << all;
  EXPECT_TRUE(std::any_of(notes.begin(), notes.end(),
                          [](const std::string& m) { return m.rfind("STATUS=sleeping; epoch 1 ok", 0) == 0; }))
      << all;
  EXPECT_EQ(notes.back(), "STOPPING=1") << all;
}
