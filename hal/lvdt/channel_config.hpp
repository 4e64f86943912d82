#pragma once
// From the validated [lvdt] settings (lvdt_settings.hpp: the keys and channel lines of
// docs/config.md) to the settings of the serial line and of each channel's driver.
// The values are checked by the configuration loader; a name these functions do not know
// (a schema changed without them) is BadConfig naming the key.
#include <chrono>

#include "core/common/result.hpp"
#include "hal/lvdt/lvdt_settings.hpp"
#include "hal/device/device_error.hpp"
#include "hal/lvdt/modbus_lvdt.hpp"
#include "hal/serial/serial_port.hpp"

namespace hal::lvdt {

// The [lvdt] path, baud and framing.
core::Result<serial::SerialConfig, device::DeviceError> lvdt_serial_config(const LvdtSettings& c);
// One channel's Modbus settings; timeout = [cycle] lvdt_ms.
core::Result<ModbusLvdtConfig, device::DeviceError> modbus_channel_config(const ChannelSettings& c,
                                                                          std::chrono::milliseconds timeout);

}  // namespace hal::lvdt
