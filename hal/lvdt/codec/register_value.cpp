#include "hal/lvdt/codec/register_value.hpp"

#include <cassert>
#include <cmath>

namespace hal::lvdt {

namespace {

uint32_t join(uint16_t first, uint16_t second, WordOrder order) {
  const uint32_t hi = order == WordOrder::HighFirst ? first : second;
  const uint32_t lo = order == WordOrder::HighFirst ? second : first;
  return hi << 16 | lo;
}

std::array<uint16_t, 2> split(uint32_t bits, WordOrder order) {
  const auto hi = static_cast<uint16_t>(bits >> 16), lo = static_cast<uint16_t>(bits & 0xFFFFu);
  return order == WordOrder::HighFirst ? std::array<uint16_t, 2>{hi, lo} : std::array<uint16_t, 2>{lo, hi};
}

double saturate(double v, double lo, double hi) { return std::isnan(v) ? 0 : std::fmin(std::fmax(std::round(v), lo), hi); }

}  // namespace

const char* data_type_name(DataType t) {
  switch (t) {
    case DataType::Int16: return "int16";
    case DataType::Uint16: return "uint16";
    case DataType::Int32: return "int32";
    case DataType::Float32: return "float32";
  }
  return "?";
}

std::optional<DataType> data_type_from_name(std::string_view name) {
  for (DataType t : {DataType::Int16, DataType::Uint16, DataType::Int32, DataType::Float32})
    if (name == data_type_name(t)) return t;
  return std::nullopt;
}

uint16_t register_count(DataType t) { return t == DataType::Int16 || t == DataType::Uint16 ? 1 : 2; }

double decode_value(DataType t, WordOrder order, std::span<const uint16_t> regs) {
  assert(regs.size() == register_count(t));
  switch (t) {
    case DataType::Int16: return static_cast<int16_t>(regs[0]);
    case DataType::Uint16: return regs[0];
    case DataType::Int32: return static_cast<int32_t>(join(regs[0], regs[1], order));
    case DataType::Float32: return modbus_float(regs[0], regs[1], order);
  }
  return 0;
}

std::array<uint16_t, 2> encode_value(DataType t, WordOrder order, double v) {
  switch (t) {
    case DataType::Int16:
      return {static_cast<uint16_t>(static_cast<int16_t>(saturate(v, -32768, 32767))), 0};
    case DataType::Uint16: return {static_cast<uint16_t>(saturate(v, 0, 65535)), 0};
    case DataType::Int32:
      return split(static_cast<uint32_t>(static_cast<int32_t>(saturate(v, -2147483648.0, 2147483647.0))), order);
    case DataType::Float32: return modbus_float_registers(static_cast<float>(v), order);
  }
  return {0, 0};
}

}  // namespace hal::lvdt
