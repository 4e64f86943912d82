#include "firmware/storage/storage_error.hpp"

namespace firmware::storage {

const char* to_string(StorageError e) {
  switch (e) {
    case StorageError::Open: return "open";
    case StorageError::Sql: return "sql";
    case StorageError::NotFound: return "not found";
    case StorageError::Refused: return "refused";
    case StorageError::Io: return "io";
    case StorageError::Quota: return "quota";
    case StorageError::Capacity: return "capacity";
    case StorageError::TimeLimit: return "time limit";
  }
  return "?";
}

}  // namespace firmware::storage
