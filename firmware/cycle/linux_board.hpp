#pragma once
// LinuxBoard: the wiring of a real board (board/rpi4, board/bbb) from its configuration,
// with the Linux drivers:
//   [instrument] protocol = geocom: GeoComInstrument over LibSerialPort (path, baud); its
//                exports (image + scan bundles or JobXML jobs) arrive in [instrument]
//                import_dir;
//                protocol = bundle: ImportStation; path is the directory watched for exports.
//   [lvdt]       protocol = modbus: ModbusLvdt (address, function, register, word order,
//                scale); ascii: AsciiLvdt; both over LibSerialPort, reply timeout
//                [cycle] lvdt_ms.
//   [gpio]       instrument_power and alarm_out by chip + line name through libgpiod
//                (GpiodLine); a line named "none" is absent (AbsentLine; no alarm output);
//                chip = sim gives the simulated GPIO chip's lines (tests, bench setups).
//   clock        the real (steady) clock for the schedule and for the step timeouts.
// Imported epochs are moved to <data>/incoming. [instrument]/[lvdt] protocol = sim belongs
// to SimBoard. start() opens every device; a missing one is one error naming the device.
#include <filesystem>
#include <memory>
#include <optional>

#include "core/config/config.hpp"
#include "firmware/cycle/cycle_devices.hpp"
#include "hal/clock/clock.hpp"
#include "hal/device/device_error.hpp"
#include "hal/import/bundle_importer.hpp"
#include "hal/simdev/sim_gpio.hpp"

namespace hal::serial {
class SerialPort;
}

namespace firmware::cycle {

class LinuxBoard {
 public:
  LinuxBoard(const core::config::Config& config, const std::filesystem::path& data_dir);
  ~LinuxBoard();

  core::Status<hal::device::DeviceError> start();
  // The devices for the epoch cycle (valid while the board lives).
  CycleDevices devices();

 private:
  core::Result<std::unique_ptr<hal::gpio::GpioLine>, hal::device::DeviceError> open_line(const std::string& key,
                                                                                        const std::string& name);

  core::config::Config cfg_;
  std::filesystem::path store_dir_;
  hal::clock::SteadyClock clock_;
  std::unique_ptr<hal::serial::SerialPort> instrument_port_, lvdt_port_;
  std::unique_ptr<hal::instrument::MultiStation> instrument_;
  std::unique_ptr<hal::sensor::DisplacementSensor> lvdt_;
  std::optional<hal::simdev::SimGpioChip> sim_chip_;
  std::unique_ptr<hal::gpio::GpioLine> power_, alarm_;
  std::unique_ptr<hal::import::BundleImporter> importer_;
};

}  // namespace firmware::cycle
