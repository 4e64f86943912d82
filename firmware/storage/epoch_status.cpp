#include "firmware/storage/epoch_status.hpp"

namespace firmware::storage {

const char* to_string(EpochStatus s) {
  switch (s) {
    case EpochStatus::Ok: return "ok";
    case EpochStatus::Flagged: return "flagged";
    case EpochStatus::Failed: return "failed";
    case EpochStatus::Cancelled: return "cancelled";
  }
  return "failed";
}

}  // namespace firmware::storage
