#include "hal/lvdt/channel_config.hpp"

#include "hal/serial/serial_framing.hpp"

namespace hal::lvdt {

using device::DeviceError;

core::Result<serial::SerialConfig, DeviceError> lvdt_serial_config(const LvdtSettings& c) {
  serial::SerialConfig s;
  s.path = c.path;
  s.baud = int(c.baud);
  if (!serial::set_framing(c.framing, s))
    return core::fail(DeviceError::BadConfig, "[lvdt] framing = '" + c.framing + "': not one of " + serial::kFramingNames);
  return s;
}

core::Result<ModbusLvdtConfig, DeviceError> modbus_channel_config(const ChannelSettings& c,
                                                                  std::chrono::milliseconds timeout) {
  ModbusLvdtConfig m;
  m.slave = uint8_t(c.address);
  m.function = uint8_t(c.function);
  m.address = uint16_t(c.reg);
  m.order = c.word_order == "lsw_first" ? WordOrder::LowFirst : WordOrder::HighFirst;
  m.scale = c.scale;
  m.offset = c.offset;
  m.status_register = c.status_register != "no";
  m.timeout = timeout;
  const auto type = data_type_from_name(c.type);
  if (!type)
    return core::fail(DeviceError::BadConfig, "[lvdt] channel " + c.id + ": type '" + c.type + "' is not one of " +
                                                  kDataTypeNames);
  m.type = *type;
  return m;
}

}  // namespace hal::lvdt
