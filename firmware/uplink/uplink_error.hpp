#pragma once
// Errors of the uplink: the outbox database, the link (TLS), the MQTT session.
#include "core/common/result.hpp"

namespace firmware::uplink {

enum class UplinkError {
  Database,  // SQLite failed (message names the database file and the statement)
  Link,      // the secure channel failed (TLS error message included)
  Refused,   // the broker refused the connection (CONNACK return code)
  Protocol,  // the broker sent something malformed or unexpected
  Timeout,   // no CONNACK / PUBACK / PINGRESP in time
  Encode,    // a record or packet does not fit its reserved buffer
  Busy,      // the database is locked by its writer (Outbox::peek)
};

template <class T>
using UplinkResult = core::Result<T, UplinkError>;
using UplinkStatus = core::Status<UplinkError>;

}  // namespace firmware::uplink
