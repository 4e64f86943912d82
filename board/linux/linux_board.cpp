#include "board/linux/linux_board.hpp"

#include <cstdio>

#include "board/linux/absent_line.hpp"
#include "hal/clock/clock_sync.hpp"
#include "hal/clock/rtc_wake_alarm.hpp"
#include "hal/gpio/gpiod_line.hpp"
#include "hal/import/import_station.hpp"
#include "hal/geocom/geocom_instrument.hpp"
#include "hal/lvdt/ascii_lvdt.hpp"
#include "hal/lvdt/channel_config.hpp"
#include "hal/lvdt/modbus_lvdt.hpp"
#include "hal/serial/libserialport_port.hpp"

namespace board::linux {

namespace fs = std::filesystem;
using hal::device::DeviceError;

namespace {

constexpr char kNone[] = "none";

bool absent(const std::string& v) { return v.empty() || v == kNone; }

// The device's message with what it is for in front ("instrument: /dev/ttyUSB0: ...").
core::Error<DeviceError> named(const char* what, const core::Error<DeviceError>& e) {
  return core::fail(e.code, std::string(what) + ": " + e.message);
}

}  // namespace

LinuxBoard::LinuxBoard(const board::common::BoardSettings& settings, const fs::path& data_dir, LineOpener lines)
    : settings_(settings), store_dir_(data_dir / "incoming"), lines_(std::move(lines)) {
  if (settings_.lvdt.channels.empty()) settings_.lvdt.channels.push_back(settings_.lvdt.key_channel());  // settings made in code
  if (!lines_)
    lines_ = [this](const std::string& name, hal::gpio::Direction direction)
        -> core::Result<std::unique_ptr<hal::gpio::GpioLine>, DeviceError> {
      auto l = hal::gpio::GpiodLine::open({settings_.gpio.chip, name, direction, false, "rgbdmon"});
      if (!l) return l.error();
      return std::unique_ptr<hal::gpio::GpioLine>(std::make_unique<hal::gpio::GpiodLine>(std::move(*l)));
    };
}

LinuxBoard::~LinuxBoard() {
  // An orderly exit disarms the watchdog (magic close); a crash never gets here.
  if (watchdog_)
    if (auto st = watchdog_->stop(); !st) std::fprintf(stderr, "rgbdmon: %s\n", st.message().c_str());
}

core::Result<std::unique_ptr<hal::gpio::GpioLine>, DeviceError> LinuxBoard::open_line(
    const std::string& key, const std::string& name, hal::gpio::Direction direction) {
  using Line = std::unique_ptr<hal::gpio::GpioLine>;
  if (absent(name)) return Line(std::make_unique<AbsentLine>());
  auto l = lines_(name, direction);
  if (!l) return named(("gpio " + key).c_str(), l.error());
  return std::move(*l);
}

core::Status<DeviceError> LinuxBoard::start() {
  const auto& ins = settings_.instrument;
  const auto& lv = settings_.lvdt;
  if (ins.protocol == "sim" || lv.protocol == "sim" || settings_.gpio.chip == "sim")
    return core::fail(DeviceError::BadConfig,
                      "[instrument]/[lvdt] protocol = sim or [gpio] chip = sim is the simulated board: "
                      "rgbdmon-sim run --board sim");

  if (!absent(settings_.watchdog.path)) {  // first: it guards the rest of the start-up too
    watchdog_ = std::make_unique<hal::watchdog::LinuxWatchdog>(settings_.watchdog.path);
    if (auto st = watchdog_->start(std::chrono::seconds(settings_.watchdog.timeout_s)); !st) return st.error();
  }
  watchdogs_.set(watchdog_.get(), service_watchdog_);
  if (watchdogs_.timeout().count() > 0) clock_.attach(watchdogs_, hal::clock::Duration(watchdogs_.timeout()) / 4);

  fs::path watch;
  if (ins.protocol == "geocom") {
    instrument_port_ = std::make_unique<hal::serial::LibSerialPort>(
        hal::serial::SerialConfig{ins.path, int(ins.baud)}, clock_);
    if (auto st = instrument_port_->open(); !st) return named("instrument", st.error());
    hal::geocom::GeoComConfig gc;
    gc.download_images = ins.image == "ftr";  // the image over FTR; the scan export in import_dir
    instrument_ = std::make_unique<hal::geocom::GeoComInstrument>(*instrument_port_, clock_, gc);
    watch = ins.import_dir;
  } else {  // bundle
    instrument_ = std::make_unique<hal::import::ImportStation>(ins.path);
    watch = ins.path;
  }

  auto ls = hal::lvdt::lvdt_serial_config(lv);
  if (!ls) return ls.error();
  lvdt_port_ = std::make_unique<hal::serial::LibSerialPort>(*ls, clock_);
  if (auto st = lvdt_port_->open(); !st) return named("lvdt", st.error());
  const std::chrono::milliseconds timeout(settings_.lvdt_timeout_ms);
  if (lv.protocol == "ascii" && lv.channels.size() > 1)
    return core::fail(DeviceError::BadConfig, "[lvdt] channel: protocol = ascii reads one gauge per line, " +
                                                  std::to_string(lv.channels.size()) + " channels configured");
  lvdt_count_ = 0;
  for (const auto& ch : lv.channels) {  // at most hal::lvdt::kMaxChannels (the loader's limit)
    if (lvdt_count_ == lvdt_.size()) return core::fail(DeviceError::BadConfig, "[lvdt] channel: too many channels");
    auto& slot = lvdt_[lvdt_count_++];
    if (lv.protocol == "modbus") {
      auto mc = hal::lvdt::modbus_channel_config(ch, timeout);
      if (!mc) return mc.error();
      slot = std::make_unique<hal::lvdt::ModbusLvdt>(*lvdt_port_, clock_, *mc);
    } else {  // ascii: one gauge per line
      hal::lvdt::AsciiLvdtConfig ac;
      ac.timeout = timeout;
      slot = std::make_unique<hal::lvdt::AsciiLvdt>(*lvdt_port_, clock_, ac);
    }
  }

  const auto& g = settings_.gpio;
  auto power = open_line("instrument_power", g.instrument_power, hal::gpio::Direction::Output);
  if (!power) return power.error();
  power_ = std::move(*power);
  if (auto st = power_->set(false); !st) return named("gpio instrument_power", st.error());
  struct Optional {  // lines the cycle does without when the board has none
    const char* key;
    const std::string& name;
    hal::gpio::Direction direction;
    std::unique_ptr<hal::gpio::GpioLine>& line;
  };
  using hal::gpio::Direction;
  for (const Optional& o : {Optional{"alarm_out", g.alarm_out, Direction::Output, alarm_},
                            Optional{"sensor_power", g.sensor_power, Direction::Output, sensor_power_},
                            Optional{"status_led", g.status_led, Direction::Output, status_led_},
                            Optional{"wake_in", g.wake_in, Direction::Input, wake_in_}}) {
    if (absent(o.name)) continue;
    auto line = open_line(o.key, o.name, o.direction);
    if (!line) return line.error();
    o.line = std::move(*line);
  }

  hal::import::ImportConfig ic;
  ic.watch_dir = watch;
  ic.store_dir = store_dir_;
  ic.image_from_instrument = ins.protocol == "geocom" && ins.image == "ftr";
  importer_ = std::make_unique<hal::import::BundleImporter>(ic, clock_);
  if (auto st = importer_->open(); !st) return core::fail(DeviceError::NotFound, "instrument exports: " + st.message());
  return {};
}

board::common::BoardDevices LinuxBoard::devices() {
  board::common::BoardDevices d;
  d.instrument = instrument_.get();
  for (size_t i = 0; i < lvdt_count_; ++i) d.lvdt[i] = {settings_.lvdt.channels[i].id, lvdt_[i].get()};
  d.lvdt_count = lvdt_count_;
  d.instrument_power = power_.get();
  d.alarm_out = alarm_.get();
  d.sensor_power = sensor_power_.get();
  d.status_led = status_led_.get();
  d.wake_in = wake_in_.get();
  d.watchdog = watchdogs_.empty() ? nullptr : &watchdogs_;
  d.importer = importer_.get();
  d.schedule_clock = &clock_;
  d.step_clock = &clock_;
  d.clock_sync = hal::clock::kernel_clock_sync;  // no supply ADC on rpi4 or bbb (docs/console.md)
  return d;
}

board::common::BoardMaker LinuxBoard::maker() {
  return [](const board::common::BoardSettings& c, const fs::path& data)
             -> core::Result<std::unique_ptr<board::common::Board>, DeviceError> {
    if (c.instrument.protocol == "sim" || c.lvdt.protocol == "sim" || c.gpio.chip == "sim")
      return core::fail(DeviceError::BadConfig,
                        "this is the simulated board's configuration; the product binary has no simulator "
                        "(rgbdmon-sim run --board sim)");
    return std::unique_ptr<board::common::Board>(std::make_unique<LinuxBoard>(c, data));
  };
}

core::Status<DeviceError> LinuxBoard::set_wake_alarm(std::int64_t unix_seconds) {
  if (absent(settings_.rtc.wakealarm)) return {};
  return hal::clock::RtcWakeAlarm(settings_.rtc.wakealarm).set(unix_seconds);
}

}  // namespace board::linux
