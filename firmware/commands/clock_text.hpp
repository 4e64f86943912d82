#pragma once
// Wall-clock text and a monotonic millisecond count for the long-running subcommands.
#include <chrono>
#include <cstdint>
#include <ctime>
#include <string>

#include "core/common/iso_time.hpp"

namespace firmware::commands {

// UTC now as ISO 8601 ("2026-12-13T05:21:00Z").
inline std::string now_iso() { return core::iso_utc(std::int64_t(std::time(nullptr))).text; }

inline std::int64_t steady_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace firmware::commands
