#pragma once
// From the appliance's configuration to what a board reads (board/common/board_settings.hpp):
// the device sections as they are, the [cycle] LVDT timeout, the [capacities] image and
// scan size and the [station] points for the simulated scene.
#include "board/common/board_settings.hpp"
#include "firmware/config/config.hpp"

namespace firmware::config {

board::common::BoardSettings board_settings(const Config& c);

}  // namespace firmware::config
