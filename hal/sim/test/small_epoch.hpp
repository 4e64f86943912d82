#pragma once
// A real contract bundle from the simulator, small and fast (320 x 240 image at the SX10's
// field of view, `scan_points` points, no supersampling, no load): for the tests of what
// reads bundles (hal/import/test, tests/firmware/board). A failure says the simulator's reason.
#include <gtest/gtest.h>

#include <filesystem>

#include "hal/sim/simulator.hpp"

namespace rgbdmon_test {

inline ::testing::AssertionResult write_small_epoch(const std::filesystem::path& dir, long scan_points) {
  hal::sim::SimConfig c;
  c.width = 320;
  c.height = 240;
  c.pixel_angle_arcsec = 18.3 * 2592 / 320;
  c.scan_points = scan_points;
  c.supersample = 1;
  c.loads_mm = {0};
  if (auto v = hal::sim::Simulator::validate(c); !v) return ::testing::AssertionFailure() << v.message();
  hal::sim::Simulator sim(c);
  if (auto w = sim.write_epoch(0, dir); !w) return ::testing::AssertionFailure() << w.message();
  return ::testing::AssertionSuccess();
}

}  // namespace rgbdmon_test
