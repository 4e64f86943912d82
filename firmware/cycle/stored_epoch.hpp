#pragma once
// One epoch as the cycle stored it: the row of the epochs table plus what the demo prints.
// The status is an enum; the row's status string is its to_string (set_status keeps the
// two together), the strings the storage schema and the office read.
#include <string>

#include "firmware/storage/epoch_status.hpp"
#include "firmware/storage/records.hpp"

namespace firmware::cycle {

struct StoredEpoch {
  storage::EpochRecord record;
  storage::EpochStatus status = storage::EpochStatus::Ok;
  int significant = 0;      // significant points beyond dh_limit_mm
  double max_abs_dh_mm = 0;
  bool reference = false;   // this epoch became the reference
  bool remeasured = false;

  void set_status(storage::EpochStatus s) {
    status = s;
    record.status = storage::to_string(s);  // reserved in start(): no allocation
  }
  // The epoch becomes failed with the reason (appended to an earlier one).
  void mark_failed(const std::string& reason) {
    record.reason = status == storage::EpochStatus::Ok ? reason : record.reason + "; " + reason;
    set_status(storage::EpochStatus::Failed);
  }
};

}  // namespace firmware::cycle
