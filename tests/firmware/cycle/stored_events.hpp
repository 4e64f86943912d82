#pragma once
// Whether one of the appliance's last 64 stored events mentions a text: for the epoch-cycle
// tests (tests/firmware/cycle).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "firmware/storage/storage.hpp"

namespace rgbdmon_test {

inline bool has_event(firmware::storage::Storage& db, const std::string& part) {
  std::vector<firmware::storage::EventRecord> ev;
  ev.reserve(64);
  EXPECT_TRUE(db.recent_events(64, ev));
  for (const auto& e : ev)
    if (e.message.find(part) != std::string::npos) return true;
  return false;
}

}  // namespace rgbdmon_test
