#pragma once
// Errors of the wire module (CBOR records and MQTT packet coding). Messages name the byte
// offset and the key or field.
#include "core/common/result.hpp"

namespace core::wire {

enum class WireError {
  BufferFull,    // the output buffer (reserved at start-up) is too small
  Truncated,     // input ends inside an item
  Malformed,     // not well-formed or not deterministic CBOR / MQTT
  WrongType,     // an item of another type than the schema says
  MissingKey,    // a required record key is absent
  BadValue,      // out of range or inconsistent
  Unsupported,   // unknown format id or major version, unsupported packet type
  CapacityExceeded,  // more items than the caller's capacity
};

template <class T>
using WireResult = core::Result<T, WireError>;
using WireStatus = core::Status<WireError>;

}  // namespace core::wire
