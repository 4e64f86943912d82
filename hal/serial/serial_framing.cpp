#include "hal/serial/serial_framing.hpp"

namespace hal::serial {

bool set_framing(std::string_view name, SerialConfig& c) {
  if (name.size() != 3 || name[0] != '8' || (name[2] != '1' && name[2] != '2')) return false;
  Parity p;
  switch (name[1]) {
    case 'N': p = Parity::None; break;
    case 'E': p = Parity::Even; break;
    case 'O': p = Parity::Odd; break;
    default: return false;
  }
  if (name[2] == '2' && p != Parity::None) return false;  // 8E2/8O2: 12-bit characters, not Modbus
  c.data_bits = 8;
  c.parity = p;
  c.stop_bits = name[2] - '0';
  return true;
}

std::string framing_name(const SerialConfig& c) {
  std::string s = std::to_string(c.data_bits);
  s += c.parity == Parity::None ? 'N' : c.parity == Parity::Even ? 'E' : 'O';
  s += std::to_string(c.stop_bits);
  return s;
}

}  // namespace hal::serial
