#pragma once
// Errors of the INI syntax (ini_document.hpp). Every message names the file and the line.
// What the keys mean, and their errors, are the appliance's schema (firmware/config).
#include "core/common/result.hpp"

namespace core::config {

enum class IniError {
  Unreadable,  // the file cannot be opened or read
  Syntax,      // a line is neither a section, a "key = value" pair, a comment nor blank
};

template <class T>
using IniResult = core::Result<T, IniError>;
using IniStatus = core::Status<IniError>;

}  // namespace core::config
