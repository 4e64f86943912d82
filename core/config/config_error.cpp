#include "core/config/config_error.hpp"

namespace core::config {

const char* to_string(ConfigError e) {
  switch (e) {
    case ConfigError::Unreadable: return "unreadable";
    case ConfigError::Syntax: return "syntax";
    case ConfigError::UnknownKey: return "unknown key";
    case ConfigError::Missing: return "missing";
    case ConfigError::BadValue: return "bad value";
    case ConfigError::OutOfRange: return "out of range";
    case ConfigError::Duplicate: return "duplicate";
  }
  return "?";
}

}  // namespace core::config
