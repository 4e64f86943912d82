#pragma once
// The level of an event (the events table's level column; the console's `log` shows it).
// to_string() is the one place that spells the stored strings.
namespace firmware::storage {

enum class EventLevel {
  Info,   // something the technician may want to know (reference set, wake input)
  Warn,   // degraded but measured (LVDT without probe, clock went back, flagged epoch)
  Error,  // a step failed, an alarm was confirmed, a record was not stored
};

const char* to_string(EventLevel l);  // "info", "warn", "error"

}  // namespace firmware::storage
