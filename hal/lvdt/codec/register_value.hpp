#pragma once
// The value a conditioner keeps in its Modbus registers, by data type:
//   int16, uint16 : one register
//   int32, float32: two registers, in a word order (WordOrder: which register carries the
//                   high 16 bits; within a register the bytes are big-endian as Modbus says)
// decode_value() gives the number the registers hold; encode_value() the registers a
// device sends for a number (the integers rounded and saturated at their range).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "hal/lvdt/codec/modbus_rtu.hpp"

namespace hal::lvdt {

enum class DataType { Int16, Uint16, Int32, Float32 };

// "int16|uint16|int32|float32": the names the configuration uses.
inline constexpr const char* kDataTypeNames = "int16|uint16|int32|float32";
const char* data_type_name(DataType t);
std::optional<DataType> data_type_from_name(std::string_view name);

// 1 for int16/uint16, 2 for int32/float32.
uint16_t register_count(DataType t);

// regs.size() must be register_count(t).
double decode_value(DataType t, WordOrder order, std::span<const uint16_t> regs);
std::array<uint16_t, 2> encode_value(DataType t, WordOrder order, double v);

}  // namespace hal::lvdt
