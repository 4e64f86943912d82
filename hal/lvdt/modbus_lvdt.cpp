#include "hal/lvdt/modbus_lvdt.hpp"

#include <array>
#include <cmath>
#include <span>

#include "core/common/strings.hpp"
#include "hal/lvdt/sensor_errors.hpp"
#include "hal/serial/serial_exchange.hpp"

namespace hal::lvdt {

using core::fail;
using core::strprintf;
using core::protocol::FeedState;
using core::protocol::ProtocolError;

ModbusLvdt::ModbusLvdt(serial::SerialPort& port, clock::Clock& clock, ModbusLvdtConfig config)
    : port_(port), clock_(clock), config_(config) {}

core::Result<Displacement, SensorError> ModbusLvdt::read() {
  const uint16_t width = register_count(config_.type);
  const uint16_t count = width + (config_.status_register ? 1 : 0);
  const auto request = modbus_read_request(config_.slave, config_.function, config_.address, count);
  const char* dev = port_.path().c_str();
  core::Error<SensorError> last{SensorError::Timeout, {}};
  for (int attempt = 0; attempt <= config_.retries; ++attempt) {
    parser_.expect(config_.slave, config_.function, count);
    auto st = serial::exchange(port_, clock_, request, config_.timeout, [&](uint8_t b) { return parser_.feed(b); });
    if (!st.ok()) {
      last = fail(from_device(st.code()), strprintf("Modbus LVDT slave %u: %s", config_.slave, st.message().c_str()));
      if (last.code == SensorError::Io) return last;
      continue;
    }
    if (*st == FeedState::Error)
      return fail(parser_.error().code == ProtocolError::Exception ? SensorError::DeviceException : SensorError::Protocol,
                  strprintf("%s: %s", dev, parser_.error().message.c_str()));
    if (config_.status_register) {
      const uint16_t flags = parser_.register_at(width);
      if (flags & 1u) return fail(SensorError::NoProbe, strprintf("%s: LVDT slave %u: no probe", dev, config_.slave));
      if (flags & 2u) return fail(SensorError::OverRange, strprintf("%s: LVDT slave %u: over range", dev, config_.slave));
    }
    const std::array<uint16_t, 2> regs{parser_.register_at(0), width > 1 ? parser_.register_at(1) : uint16_t(0)};
    const double mm = decode_value(config_.type, config_.order, std::span(regs.data(), width)) * config_.scale +
                      config_.offset;
    if (!std::isfinite(mm) || std::fabs(mm) > config_.range_mm)
      return fail(SensorError::OverRange, strprintf("%s: LVDT slave %u: reading outside +-%g mm", dev, config_.slave,
                                                    config_.range_mm));
    return Displacement{mm};
  }
  return last;
}

}  // namespace hal::lvdt
