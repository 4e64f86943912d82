#include "board/sim/sim_board.hpp"

#include "board/linux/linux_board.hpp"
#include "hal/lvdt/channel_config.hpp"

namespace board::sim {

namespace fs = std::filesystem;
using hal::device::DeviceError;

namespace {

hal::sim::SimConfig sim_config(const board::common::BoardSettings& c, const SimBoardOptions& o) {
  hal::sim::SimConfig s;
  const double full_width = s.width;
  s.width = int(c.image_width);
  s.height = int(c.image_height);
  s.pixel_angle_arcsec *= full_width / double(s.width);
  s.supersample = o.supersample;
  s.scan_points = o.scan_points > 0 ? o.scan_points : long(c.scan_points) * 3 / 4;
  s.loads_mm = o.loads_mm;
  s.seed = o.seed;
  s.threads = 2;
  return s;
}

std::vector<std::string> line_names(const board::common::GpioSettings& g) {
  std::vector<std::string> names;
  for (const auto* n : {&g.instrument_power, &g.sensor_power, &g.status_led, &g.alarm_out, &g.wake_in})
    if (!n->empty()) names.push_back(*n);
  return names;
}

}  // namespace

SimBoard::SimBoard(const board::common::BoardSettings& settings, const fs::path& data_dir, SimBoardOptions options)
    : settings_(settings),
      opt_(std::move(options)),
      dev_dir_(data_dir / "dev"),
      import_dir_(data_dir / "import"),
      store_dir_(data_dir / "incoming"),
      chip_(line_names(settings.gpio)) {
  if (settings_.lvdt.channels.empty()) settings_.lvdt.channels.push_back(settings_.lvdt.key_channel());  // settings made in code
}

SimBoard::~SimBoard() = default;

core::Status<DeviceError> SimBoard::start() {
  std::error_code ec;
  for (const auto& d : {dev_dir_, import_dir_}) {
    fs::create_directories(d, ec);
    if (ec) return core::fail(DeviceError::Io, d.string() + ": cannot create: " + ec.message());
  }
  const auto sc = sim_config(settings_, opt_);
  if (auto st = hal::sim::Simulator::validate(sc); !st)
    return core::fail(DeviceError::BadConfig, "sim board: " + st.message());
  sim_ = std::make_unique<hal::sim::Simulator>(sc);

  hal::geocom::sim::SimGeoComScene scene;
  scene.station = {sc.origin.x(), sc.origin.y(), sc.origin.z(), 0};
  scene.targets = opt_.prisms.empty() ? settings_.control_points : opt_.prisms;
  geocom_ = std::make_unique<hal::geocom::sim::SimGeoComDevice>((dev_dir_ / "geocom").string(), scene);
  // Every configured channel on one simulated bus, each channel its own driver.
  const std::chrono::milliseconds lvdt_timeout = hal::lvdt::ModbusLvdtConfig{}.timeout;  // the driver's default, as before
  std::array<hal::lvdt::sim::SimLvdtConfig, hal::lvdt::kMaxChannels> sim_channels{};
  lvdt_count_ = 0;
  for (const auto& ch : settings_.lvdt.channels) {
    if (lvdt_count_ == lvdt_.size()) return core::fail(DeviceError::BadConfig, "[lvdt] channel: too many channels");
    auto mc = hal::lvdt::modbus_channel_config(ch, lvdt_timeout);
    if (!mc) return mc.error();
    lvdt_config_[lvdt_count_] = *mc;
    sim_channels[lvdt_count_++] = hal::lvdt::sim::sim_channel_for(*mc);
  }
  auto ls = hal::lvdt::lvdt_serial_config(settings_.lvdt);
  if (!ls) return ls.error();
  lvdt_dev_ = std::make_unique<hal::lvdt::sim::SimModbusLvdt>(
      (dev_dir_ / "lvdt").string(), std::span<const hal::lvdt::sim::SimLvdtConfig>(sim_channels.data(), lvdt_count_),
      hal::lvdt::sim::SimLineFraming{ls->parity, ls->stop_bits});
  if (auto st = geocom_->start(); !st) return st;
  if (auto st = lvdt_dev_->start(); !st) return st;

  hal::serial::SerialConfig gs;
  gs.path = geocom_->path();
  gs.baud = int(settings_.instrument.baud);
  geocom_port_ = std::make_unique<hal::serial::TermiosSerialPort>(gs, steady_);
  ls->path = lvdt_dev_->path();
  lvdt_port_ = std::make_unique<hal::serial::TermiosSerialPort>(*ls, steady_);
  if (auto st = geocom_port_->open(); !st) return st;
  if (auto st = lvdt_port_->open(); !st) return st;

  hal::geocom::GeoComConfig gc;
  gc.reply_timeout = opt_.reply_timeout;
  gc.retries = opt_.retries;
  gc.measure_wait_ms = 500;
  const bool ftr = settings_.instrument.image == "ftr";  // the image over FTR, the scan as an export
  gc.download_images = ftr;
  gc.block_timeout = opt_.reply_timeout;
  instrument_ = std::make_unique<hal::geocom::GeoComInstrument>(*geocom_port_, steady_, gc);
  for (size_t i = 0; i < lvdt_count_; ++i)
    lvdt_[i] = std::make_unique<hal::lvdt::ModbusLvdt>(*lvdt_port_, steady_, lvdt_config_[i]);
  station_ = std::make_unique<SimExportingStation>(*instrument_, *sim_, *lvdt_dev_, import_dir_,
                                                   ftr ? geocom_.get() : nullptr);

  auto power = chip_.line(settings_.gpio.instrument_power, hal::gpio::Direction::Output);
  if (!power) return power.error();
  power_ = std::make_unique<SimPowerLine>(std::move(*power), *geocom_);
  if (auto st = power_->set(false); !st) return st;  // the instrument sleeps until the first wake
  if (!settings_.gpio.alarm_out.empty()) {
    auto alarm = chip_.line(settings_.gpio.alarm_out, hal::gpio::Direction::Output);
    if (!alarm) return alarm.error();
    alarm_.emplace(std::move(*alarm));
  }
  hal::import::ImportConfig ic;
  ic.watch_dir = import_dir_;
  ic.store_dir = store_dir_;
  ic.settle = opt_.import_settle;
  ic.image_from_instrument = ftr;
  importer_ = std::make_unique<hal::import::BundleImporter>(ic, steady_);
  if (auto st = importer_->open(); !st) return core::fail(DeviceError::Io, st.message());
  return {};
}

board::common::BoardDevices SimBoard::devices() {
  board::common::BoardDevices d;
  d.instrument = station_.get();
  for (size_t i = 0; i < lvdt_count_; ++i) d.lvdt[i] = {settings_.lvdt.channels[i].id, lvdt_[i].get()};
  d.lvdt_count = lvdt_count_;
  d.instrument_power = power_.get();
  d.alarm_out = alarm_ ? &*alarm_ : nullptr;
  d.importer = importer_.get();
  d.schedule_clock = &sim_clock_;
  d.step_clock = &steady_;
  d.clock_sync = [] { return std::string("simulated"); };
  d.on_wake = [this](std::int64_t n) { station_->set_load_step(int(n)); };
  return d;
}

board::common::BoardMaker SimBoard::maker(SimBoardOptions options) {
  return [options](const board::common::BoardSettings& c, const fs::path& data)
             -> core::Result<std::unique_ptr<board::common::Board>, DeviceError> {
    if (c.instrument.protocol == "sim")
      return std::unique_ptr<board::common::Board>(std::make_unique<SimBoard>(c, data, options));
    return board::linux::LinuxBoard::maker()(c, data);
  };
}

}  // namespace board::sim
