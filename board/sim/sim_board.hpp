#pragma once
// SimBoard: the wiring of the simulated board (board/sim). It starts the simulated devices
// in-process on real pseudo-terminals (SimGeoComDevice, SimModbusLvdt, SimGpioChip), opens
// them through the real drivers (GeoComInstrument and ModbusLvdt over TermiosSerialPort:
// libserialport 0.1.1 cannot open a pty, and the test shim is never linked into the
// product), and lets the simulated beam (hal::sim::Simulator) export one epoch bundle per
// CAM_TakeImage into the import directory that the BundleImporter watches. The simulated
// camera has the capacities' image size (pixel angle scaled so the field of view stays that
// of the 2592 x 1944 SX10-like camera), so a demo site file can ask for small images.
// Sleeping between epochs uses a SimClock: days of schedule run in seconds.
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "board/common/board.hpp"
#include "board/common/board_settings.hpp"
#include "board/sim/sim_exporting_station.hpp"
#include "board/sim/sim_power_line.hpp"
#include "hal/clock/sim/sim_clock.hpp"
#include "hal/import/bundle_importer.hpp"
#include "hal/geocom/geocom_instrument.hpp"
#include "hal/lvdt/modbus_lvdt.hpp"
#include "hal/serial/termios_serial_port.hpp"
#include "hal/sim/simulator.hpp"
#include "hal/geocom/sim/sim_geocom_device.hpp"
#include "hal/gpio/sim/sim_gpio.hpp"
#include "hal/lvdt/sim/sim_lvdt.hpp"

namespace board::sim {

struct SimBoardOptions {
  std::vector<double> loads_mm = {0, 2, 4, 6, 8, 10};  // one per epoch, cycling
  // Where the simulated control-point prisms really are (world E N H); empty = exactly at
  // the configured control points. Tests move one to fail the station check.
  std::vector<std::array<double, 3>> prisms;
  std::chrono::milliseconds reply_timeout{500};  // GeoCOM
  int retries = 1;
  int supersample = 2;
  long scan_points = 0;  // 0 = 3/4 of the capacity
  std::uint64_t seed = 1;
  // The importer's settle time. The simulated export is renamed into place complete, so 0
  // is safe: the bundle is then taken at the second look (the allocation test uses it, for
  // the same number of polls in every epoch).
  std::chrono::milliseconds import_settle{50};
};

class SimBoard final : public board::common::Board {
 public:
  SimBoard(const board::common::BoardSettings& settings, const std::filesystem::path& data_dir, SimBoardOptions options = {});
  ~SimBoard() override;

  // Starts the devices and opens the drivers; the message names what failed.
  core::Status<hal::device::DeviceError> start() override;
  // The devices for the epoch cycle (valid while the board lives).
  board::common::BoardDevices devices() override;
  bool simulated_clock() const override { return true; }

  // rgbdmon-sim's boards: this one for [instrument] protocol = sim, else the Linux board.
  static board::common::BoardMaker maker(SimBoardOptions options);

  hal::geocom::sim::SimGeoComDevice& geocom() { return *geocom_; }
  hal::lvdt::sim::SimModbusLvdt& lvdt_device() { return *lvdt_dev_; }
  hal::gpio::sim::SimGpioChip& gpio() { return chip_; }
  SimExportingStation& station() { return *station_; }
  hal::sim::Simulator& simulator() { return *sim_; }
  hal::clock::sim::SimClock& schedule_clock() { return sim_clock_; }
  const std::filesystem::path& import_dir() const { return import_dir_; }

 private:
  board::common::BoardSettings settings_;
  SimBoardOptions opt_;
  std::filesystem::path dev_dir_, import_dir_, store_dir_;
  hal::clock::SteadyClock steady_;
  hal::clock::sim::SimClock sim_clock_;
  std::unique_ptr<hal::sim::Simulator> sim_;
  std::unique_ptr<hal::geocom::sim::SimGeoComDevice> geocom_;
  std::unique_ptr<hal::lvdt::sim::SimModbusLvdt> lvdt_dev_;
  hal::gpio::sim::SimGpioChip chip_;
  std::unique_ptr<hal::serial::TermiosSerialPort> geocom_port_, lvdt_port_;
  std::unique_ptr<hal::geocom::GeoComInstrument> instrument_;
  std::array<hal::lvdt::ModbusLvdtConfig, hal::lvdt::kMaxChannels> lvdt_config_{};
  std::array<std::unique_ptr<hal::lvdt::ModbusLvdt>, hal::lvdt::kMaxChannels> lvdt_;  // one per channel
  size_t lvdt_count_ = 0;
  std::unique_ptr<SimExportingStation> station_;
  std::unique_ptr<SimPowerLine> power_;
  std::optional<hal::gpio::sim::SimGpioLine> alarm_;
  std::unique_ptr<hal::import::BundleImporter> importer_;
};

}  // namespace board::sim
