#pragma once
// The harder simulator of issue 12, all at once: natural wood, a moving cast shadow,
// pointing errors (stated in epoch.json), a calibration residual, a pole in epoch 2.
// precision_test and subpixel_budget_test start from it.
#include "hal/sim/sim_config.hpp"

namespace rgbdmon_test {

inline hal::sim::SimConfig harder(hal::sim::SimConfig sc = {}) {
  sc.beam_texture = hal::sim::BeamTexture::Wood;
  sc.shadow = true;
  sc.pointing_deg = 0.02;
  sc.calib_dcx_px = 0.6;
  sc.calib_dcy_px = -0.4;
  sc.calib_radial_px = 1.5;
  sc.occluder_epoch = 2;
  return sc;
}

}  // namespace rgbdmon_test
