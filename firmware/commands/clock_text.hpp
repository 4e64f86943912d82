#pragma once
// Wall-clock text and a monotonic millisecond count for the long-running subcommands.
#include <chrono>
#include <cstdint>
#include <ctime>
#include <string>

namespace firmware::commands {

// UTC now as ISO 8601 ("2026-12-13T05:21:00Z").
inline std::string iso_utc(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}
inline std::string now_iso() { return iso_utc(std::time(nullptr)); }

inline std::int64_t steady_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace firmware::commands
