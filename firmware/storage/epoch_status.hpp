#pragma once
// The status of a stored epoch (the epochs table's status column). The strings are the
// storage schema's, which the office and the contract read: to_string() is the one place
// that spells them.
namespace firmware::storage {

enum class EpochStatus {
  Ok,       // measured and processed (or became the reference)
  Flagged,  // measured but not processed: the station check failed (station moved)
  Failed,   // a step failed; the reason says which and why
  Cancelled,  // cancelled while it ran (console `epoch cancel`, Ctrl-C): not processed
};

const char* to_string(EpochStatus s);  // "ok", "flagged", "failed", "cancelled"

}  // namespace firmware::storage
