#pragma once
// The schema of the configuration: one FieldSpec per "[section] key" with its kind, its
// allowed range or choices, its default (none = required) and where it lives in Config.
// The loader, `config show` and `config set` all walk this one table.
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "firmware/config/config.hpp"

namespace firmware::config {

enum class FieldKind {
  Integer,  // min..max, or one of `choices` when given ("9600|19200")
  Real,     // min..max
  Text,     // length min..max
  Name,     // length min..max, only A-Z a-z 0-9 - _ . (ids in MQTT topics and file names)
  Choice,   // one of `choices` ("geocom|bundle|sim")
  Window,   // "HH:MM-HH:MM"
};

struct FieldSpec {
  const char* section;
  const char* key;
  FieldKind kind;
  double min, max;
  const char* choices;   // nullptr = any in range
  const char* fallback;  // nullptr = required
  const char* unit;      // for messages and help ("s", "mm", "")
  std::variant<std::int64_t& (*)(Config&), double& (*)(Config&), std::string& (*)(Config&)> target;
};

// The repeated key of the control points (not in the table: it is a list).
inline constexpr const char* kPointSection = "station";
inline constexpr const char* kPointKey = "point";
inline constexpr size_t kMaxControlPoints = 16;

// The repeated key of the LVDT channels (not in the table: a list, parsed by
// lvdt_channels.hpp), and the data types a channel's registers can hold.
inline constexpr const char* kLvdtSection = "lvdt";
inline constexpr const char* kLvdtChannelKey = "channel";
inline constexpr const char* kLvdtTypes = "int16|uint16|int32|float32";

std::span<const FieldSpec> schema();
const FieldSpec* find_field(std::string_view section, std::string_view key);
// "integer 60 .. 604800 s", "one of geocom|bundle|sim", "text of 1 .. 32 characters".
std::string allowed(const FieldSpec& f);
// The field's value in c as it would be written in the file.
std::string format_value(const FieldSpec& f, const Config& c);

}  // namespace firmware::config
