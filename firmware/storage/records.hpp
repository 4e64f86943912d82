#pragma once
// The rows of the appliance database (tables epochs, results, events).
#include <cstdint>
#include <optional>
#include <string>

namespace firmware::storage {

struct EpochRecord {
  std::int64_t id = 0;  // 0 on add_epoch() = the next free id
  std::string time;     // ISO 8601 UTC
  std::string status;   // "ok", "flagged" (e.g. station moved), "failed", "cancelled" (EpochStatus)
  std::string reason;   // why flagged or failed; "" when ok
  std::int64_t features = 0;
  std::optional<double> mean_dh_mm, max_dh_mm, lvdt_mm;
  bool significant = false;  // a displacement beyond its limit and significant
  bool alarm = false;        // confirmed by the re-measurement, alarm raised
};

struct ResultRow {  // one accepted feature (columns as in displacements.csv)
  std::int64_t feature_id = 0;
  double ref_u = 0, ref_v = 0, cur_u = 0, cur_v = 0;
  double dx_mm = 0, dy_mm = 0, dh_mm = 0, d3d_mm = 0, sigma_dh_mm = 0;
};

struct EventRecord {
  std::int64_t id = 0;
  std::string time;
  std::string level;   // "info", "warn", "error"
  std::string source;  // "cycle", "console", "storage", ...
  std::string message;
};

}  // namespace firmware::storage
