#include "firmware/storage/epoch_status.hpp"

namespace firmware::storage {

const char* to_string(EpochStatus s) {
  switch (s) {
    case EpochStatus::Ok: return "ok";
    case EpochStatus::Flagged: return "flagged";
    case EpochStatus::Failed: return "failed";
  }
  return "failed";
}

}  // namespace firmware::storage
