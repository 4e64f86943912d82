#pragma once
// What a board wires for the epoch cycle: the devices behind the hal interfaces. Every
// pointer is required except the lvdt channels (none: no contact sensor), alarm_out, sensor_power, status_led,
// wake_in (the board has no such line) and watchdog. The cycle adds what is not a device
// (firmware/cycle/cycle_devices.hpp: the uplink).
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "hal/clock/clock.hpp"
#include "hal/gpio/gpio_line.hpp"
#include "hal/import/bundle_importer.hpp"
#include "hal/instrument/multi_station.hpp"
#include "hal/lvdt/displacement_sensor.hpp"
#include "hal/watchdog/watchdog.hpp"

namespace board::common {

// One LVDT channel ([lvdt] channel lines, docs/config.md): its id and its driver.
struct LvdtChannel {
  std::string id;  // the sensor's id in the epoch bundles and records ("LVDT1")
  hal::lvdt::DisplacementSensor* sensor = nullptr;
};

struct BoardDevices {
  hal::instrument::MultiStation* instrument = nullptr;
  std::array<LvdtChannel, hal::lvdt::kMaxChannels> lvdt{};  // the first lvdt_count are wired
  size_t lvdt_count = 0;
  hal::gpio::GpioLine* instrument_power = nullptr;
  hal::gpio::GpioLine* alarm_out = nullptr;
  hal::gpio::GpioLine* sensor_power = nullptr;  // the LVDT's power: on for each reading
  hal::gpio::GpioLine* status_led = nullptr;    // on while an epoch runs
  hal::gpio::GpioLine* wake_in = nullptr;       // input (a technician's button), logged at wake
  hal::watchdog::Watchdog* watchdog = nullptr;  // kicked before every step
  hal::import::BundleImporter* importer = nullptr;
  hal::clock::Clock* schedule_clock = nullptr;  // sleeping between epochs (SimClock on sim)
  hal::clock::Clock* step_clock = nullptr;      // step timeouts and polling (real time)
  // Told at wake with the number of the epoch about to be measured (0, 1, ...): the sim
  // board selects the simulated beam's load step with it.
  std::function<void(std::int64_t)> on_wake;
  // Board data for the console's `status`, one line each: the clock's sync state (the
  // kernel's on a real board, "simulated" on sim) and the supply voltage or battery where
  // the board has an ADC wired to it (unset = "none": rpi4, bbb and sim have none).
  std::function<std::string()> clock_sync;
  std::function<std::string()> supply;
};

}  // namespace board::common
