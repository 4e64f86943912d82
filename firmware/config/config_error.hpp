#pragma once
// Errors of the appliance's configuration. Every message names the file, the line (when the
// value came from one) and the field as "[section] key", plus what would be allowed.
#include "core/common/result.hpp"
#include "core/config/ini_error.hpp"

namespace firmware::config {

enum class ConfigError {
  Unreadable,  // the file cannot be opened or read
  Syntax,      // a line is neither a section, a "key = value" pair, a comment nor blank
  UnknownKey,  // a key the schema does not know (typos are errors, not silently ignored)
  Missing,     // a required field is absent from every file
  BadValue,    // a value of the wrong type or form
  OutOfRange,  // a number outside its allowed range, a text too long, a choice not allowed
  Duplicate,   // a key other than [station] point set twice in one file
};

template <class T>
using ConfigResult = core::Result<T, ConfigError>;
using ConfigStatus = core::Status<ConfigError>;

// An error of the INI syntax (core/config) as the configuration's, message unchanged.
inline core::Error<ConfigError> from_ini(const core::Error<core::config::IniError>& e) {
  return core::fail(e.code == core::config::IniError::Unreadable ? ConfigError::Unreadable : ConfigError::Syntax,
                    e.message);
}

}  // namespace firmware::config
