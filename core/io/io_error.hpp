#pragma once
#include "core/common/result.hpp"

namespace core::io {

enum class IoError {
  NotFound,          // file or directory missing
  Unreadable,        // cannot open / read
  Parse,             // syntax error (message names file and line or byte offset)
  MissingKey,        // required key absent (message names key and file)
  BadValue,          // key present but of wrong type or out of range
  Unsupported,       // format, version, model or extension not supported
  Truncated,         // file ends before the data it announces
  CapacityExceeded,  // more data than the reserved capacity
  Decode,            // image does not decode
  Write,             // cannot write output
};

template <class T>
using IoResult = core::Result<T, IoError>;
using IoStatus = core::Status<IoError>;

}  // namespace core::io
