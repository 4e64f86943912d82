#pragma once
// The character framing of a serial line as installers write it: data bits, parity
// (N none, E even, O odd), stop bits — "8N1", "8E1", "8O1", "8N2". Modbus RTU's
// specification (Modbus over Serial Line V1.02, 2.5.1) asks for 8E1 by default and 8N2
// when there is no parity; many devices ship 8N1.
#include <string>
#include <string_view>

#include "hal/serial/serial_port.hpp"

namespace hal::serial {

inline constexpr const char* kFramingNames = "8N1|8E1|8O1|8N2";

// Sets data_bits, parity and stop_bits of c; false (c unchanged) for another name.
bool set_framing(std::string_view name, SerialConfig& c);
// "8E1" for c's settings.
std::string framing_name(const SerialConfig& c);

}  // namespace hal::serial
