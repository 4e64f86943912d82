#pragma once
// The [lvdt] section as plain values (docs/config.md): the serial line, the channels'
// defaults and the channel lines. Filled and range-checked by the appliance's configuration
// loader (firmware/config); read by the board (board/common/board_settings.hpp) and turned
// into driver settings by channel_config.hpp. Header-only on purpose: the configuration
// (and its fuzz target) includes it without linking the drivers.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace hal::lvdt {

// One LVDT channel: [lvdt] channel = ID key=value ... (the [lvdt] keys of the same names
// are each channel's defaults); without channel lines, one channel LVDT1 of those keys.
struct ChannelSettings {
  std::string id;                  // the sensor's id in the epoch bundles and records
  std::int64_t address = 0;        // Modbus slave address
  std::int64_t function = 0;       // Modbus function 3 (holding) or 4 (input registers)
  std::int64_t reg = 0;            // the first register of the value
  std::string type = "float32";    // int16 | uint16 | int32 | float32
  std::string word_order = "msw_first";  // msw_first | lsw_first (int32, float32)
  double scale = 1.0;              // mm per unit of the conditioner's value
  double offset = 0;               // mm added after scaling
  std::string status_register = "yes";  // yes (flags in the register after the value) | no
};

struct LvdtSettings {
  std::string protocol;  // modbus | ascii | sim
  std::string path;
  std::int64_t baud = 0;
  std::string framing = "8E1";  // 8N1 | 8E1 | 8O1 | 8N2 (docs/config.md: why 8E1)
  std::int64_t address = 0;        // the channels' defaults, as ChannelSettings
  std::int64_t function = 0;
  std::int64_t reg = 0;
  std::string type = "float32";
  std::string word_order = "msw_first";
  double scale = 1.0;
  double offset = 0;
  std::string status_register = "yes";
  std::int64_t warmup_ms = 0;  // after switching [gpio] sensor_power on, before reading
  std::vector<ChannelSettings> channels;  // 1 .. kMaxChannels after loading

  // A channel of the keys above: LVDT1, the only one when no channel lines are given.
  ChannelSettings key_channel(std::string id = "LVDT1") const {
    return {std::move(id), address, function, reg, type, word_order, scale, offset, status_register};
  }
};

}  // namespace hal::lvdt
