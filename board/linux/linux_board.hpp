#pragma once
// LinuxBoard: the wiring of a real board (board/rpi4, board/bbb) from its configuration,
// with the Linux drivers:
//   [instrument] protocol = geocom: GeoComInstrument over LibSerialPort (path, baud); its
//                exports (image + scan bundles or JobXML jobs) arrive in [instrument]
//                import_dir;
//                protocol = bundle: ImportStation; path is the directory watched for exports.
//   [lvdt]       protocol = modbus: one ModbusLvdt per channel (address, function,
//                register, type, word order, scale, offset; hal/lvdt/channel_config.hpp);
//                ascii: AsciiLvdt; all over one LibSerialPort (path, baud, framing), reply
//                timeout [cycle] lvdt_ms.
//   [gpio]       instrument_power, sensor_power, status_led, alarm_out (outputs, off at
//                start) and wake_in (input) by chip + line name through libgpiod
//                (GpiodLine); a line named "none" is absent (AbsentLine for the instrument's
//                power, no device otherwise). Tests inject their own line opener (a
//                simulated chip); chip = sim is refused: that is the sim board's.
//   [watchdog]   path (e.g. /dev/watchdog; "none" = no watchdog): LinuxWatchdog armed with
//                timeout_s at start(), kicked by the cycle before every step and by the
//                clock in every wait (KickingClock, slices of a quarter of the timeout);
//                the board's destructor stops it with the magic close (an orderly exit),
//                a crash or hang leaves it armed. A service watchdog (systemd's
//                WatchdogSec=, add_service_watchdog) is kicked with it (WatchdogPair; the
//                clock's slices are a quarter of the shorter timeout).
//   [rtc]        wakealarm (sysfs path; "none" = not set by rgbdmon): set_wake_alarm().
//   clock        the real (steady) clock for the schedule and for the step timeouts.
// Imported epochs are moved to <data>/incoming. [instrument]/[lvdt] protocol = sim and
// [gpio] chip = sim belong to board::sim::SimBoard (rgbdmon-sim), never to this one. start() opens every device; a missing one is one error naming the device.
// A value "none" or empty means absent for the GPIO lines, the watchdog and the RTC.
#include <array>
#include <filesystem>
#include <functional>
#include <memory>

#include "board/common/board.hpp"
#include "board/common/board_settings.hpp"
#include "hal/clock/clock.hpp"
#include "hal/device/device_error.hpp"
#include "hal/gpio/gpiod_line.hpp"
#include "hal/import/bundle_importer.hpp"
#include "hal/instrument/multi_station.hpp"
#include "hal/lvdt/displacement_sensor.hpp"
#include "hal/watchdog/kicking_clock.hpp"
#include "hal/watchdog/linux_watchdog.hpp"
#include "hal/watchdog/watchdog_pair.hpp"

#ifdef linux  // predefined in the GNU dialects (-std=gnu++20); the project builds with -std=c++20
#error "board::linux needs CMAKE_CXX_EXTENSIONS OFF: 'linux' is a predefined macro in GNU mode"
#endif

namespace hal::serial {
class SerialPort;
}

namespace board::linux {

class LinuxBoard final : public board::common::Board {
 public:
  // Opens one GPIO line by name ([gpio] chip is the board's); the default is libgpiod.
  using LineOpener = std::function<core::Result<std::unique_ptr<hal::gpio::GpioLine>, hal::device::DeviceError>(
      const std::string& name, hal::gpio::Direction direction)>;

  LinuxBoard(const board::common::BoardSettings& settings, const std::filesystem::path& data_dir, LineOpener lines = nullptr);
  ~LinuxBoard() override;

  core::Status<hal::device::DeviceError> start() override;
  board::common::BoardDevices devices() override;
  // [rtc] wakealarm; nothing to do when none.
  core::Status<hal::device::DeviceError> set_wake_alarm(std::int64_t unix_seconds) override;
  void add_service_watchdog(hal::watchdog::Watchdog* w) override { service_watchdog_ = w; }

  // The product's boards: a LinuxBoard, or for a simulated configuration an error that says
  // the simulator is in rgbdmon-sim.
  static board::common::BoardMaker maker();

 private:
  core::Result<std::unique_ptr<hal::gpio::GpioLine>, hal::device::DeviceError> open_line(
      const std::string& key, const std::string& name, hal::gpio::Direction direction);

  board::common::BoardSettings settings_;
  std::filesystem::path store_dir_;
  hal::clock::SteadyClock steady_;
  hal::watchdog::KickingClock clock_{steady_};  // every driver and the cycle wait on it
  std::unique_ptr<hal::watchdog::LinuxWatchdog> watchdog_;
  hal::watchdog::Watchdog* service_watchdog_ = nullptr;  // systemd's, kicked with the board's
  hal::watchdog::WatchdogPair watchdogs_;
  std::unique_ptr<hal::serial::SerialPort> instrument_port_, lvdt_port_;
  std::unique_ptr<hal::instrument::MultiStation> instrument_;
  std::array<std::unique_ptr<hal::lvdt::DisplacementSensor>, hal::lvdt::kMaxChannels> lvdt_;  // one per channel
  size_t lvdt_count_ = 0;
  LineOpener lines_;
  std::unique_ptr<hal::gpio::GpioLine> power_, alarm_, sensor_power_, status_led_, wake_in_;
  std::unique_ptr<hal::import::BundleImporter> importer_;
};

}  // namespace board::linux
