#pragma once
// ISO 8601 UTC text ("2026-12-13T05:21:00Z") for a Unix time in seconds: the one place
// that formats it (epoch and event times, the console's clock, the schedule). No heap:
// the text is in the returned value (assigning it to a reserved string does not allocate).
#include <cstdint>

namespace core {

struct IsoTime {
  char text[32];  // "YYYY-MM-DDTHH:MM:SSZ" and its terminator, or "" where gmtime fails
};

IsoTime iso_utc(std::int64_t unix_seconds);

}  // namespace core
