#pragma once
// The fixture both GeoCOM test files stand on: a SimGeoComDevice behind a real pty, the
// production libserialport driver on its slave (reopening fast), and a GeoComInstrument
// on that port. open() starts the three; a failure is fatal for the test (SetUp stops).
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>

#include "hal/clock/clock.hpp"
#include "hal/geocom/geocom_instrument.hpp"
#include "hal/geocom/sim/sim_geocom_device.hpp"
#include "hal/serial/libserialport_port.hpp"
#include "tests/support/temp_dir.hpp"

namespace rgbdmon_test {

class GeoComOnPty : public ::testing::Test {
 protected:
  void open(const std::string& link_name, const hal::geocom::sim::SimGeoComScene& scene,
            const hal::geocom::GeoComConfig& config) {
    using namespace std::chrono_literals;
    ASSERT_TRUE(dir_.ok());
    dev_ = std::make_unique<hal::geocom::sim::SimGeoComDevice>(dir_.file(link_name), scene);
    ASSERT_TRUE(dev_->start().ok());
    port_ = std::make_unique<hal::serial::LibSerialPort>(
        hal::serial::SerialConfig{.path = dev_->path(), .baud = 115200, .reopen_backoff_min = 10ms,
                                  .reopen_backoff_max = 40ms},
        clock_);
    auto s = port_->open();
    ASSERT_TRUE(s.ok()) << s.message();
    inst_ = std::make_unique<hal::geocom::GeoComInstrument>(*port_, clock_, config);
  }

  rgbdmon_test::TempDir dir_;
  hal::clock::SteadyClock clock_;
  std::unique_ptr<hal::geocom::sim::SimGeoComDevice> dev_;
  std::unique_ptr<hal::serial::LibSerialPort> port_;
  std::unique_ptr<hal::geocom::GeoComInstrument> inst_;
};

}  // namespace rgbdmon_test
