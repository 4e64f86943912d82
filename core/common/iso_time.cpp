#include "core/common/iso_time.hpp"

#include <ctime>

namespace core {

IsoTime iso_utc(std::int64_t unix_seconds) {
  IsoTime out{};
  const std::time_t t = std::time_t(unix_seconds);
  std::tm tm{};
  if (!gmtime_r(&t, &tm)) return out;
  if (std::strftime(out.text, sizeof out.text, "%Y-%m-%dT%H:%M:%SZ", &tm) == 0) out.text[0] = '\0';
  return out;
}

}  // namespace core
