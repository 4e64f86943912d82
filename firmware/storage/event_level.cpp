#include "firmware/storage/event_level.hpp"

namespace firmware::storage {

const char* to_string(EventLevel l) {
  switch (l) {
    case EventLevel::Info: return "info";
    case EventLevel::Warn: return "warn";
    case EventLevel::Error: return "error";
  }
  return "error";
}

}  // namespace firmware::storage
