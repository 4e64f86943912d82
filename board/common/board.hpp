#pragma once
// A board: the wiring of one kind of hardware from the configuration (board/linux: the
// Raspberry Pi 4 and BeagleBone Black with the Linux drivers; board/sim: the simulated
// devices, only in rgbdmon-sim). `rgbdmon run` makes one, starts it and hands its devices
// to the epoch cycle.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "board/common/board_devices.hpp"
#include "board/common/board_settings.hpp"
#include "hal/device/device_error.hpp"
#include "hal/watchdog/watchdog.hpp"

namespace board::common {

class Board {
 public:
  virtual ~Board() = default;
  // Opens every device; a missing one is one error naming it.
  virtual core::Status<hal::device::DeviceError> start() = 0;
  // The devices for the epoch cycle (valid while the board lives).
  virtual BoardDevices devices() = 0;
  // The RTC wakes the board at unix_seconds (nothing to do where it has none).
  virtual core::Status<hal::device::DeviceError> set_wake_alarm(std::int64_t unix_seconds) { return {}; }
  // A watchdog beside the board's own (systemd's WatchdogSec=, hal::systemd::SdNotifier),
  // given before start(): the board kicks it wherever it kicks its own (a board on a
  // simulated clock ignores it; `rgbdmon run` kicks it at every step as well).
  virtual void add_service_watchdog(hal::watchdog::Watchdog*) {}
  // Whether the schedule runs on a simulated clock (days in seconds).
  virtual bool simulated_clock() const { return false; }
};

// The board for a configuration and data directory, or why there is none in this binary.
using BoardMaker = std::function<core::Result<std::unique_ptr<Board>, hal::device::DeviceError>(
    const BoardSettings& settings, const std::filesystem::path& data_dir)>;

}  // namespace board::common
