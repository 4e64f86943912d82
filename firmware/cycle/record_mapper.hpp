#pragma once
// RecordMapper: one epoch's result into the records that leave the cycle: storage's
// result rows, the uplink's summary and points (core/wire rgbdmon/1, micrometres) and the
// reference's geometry (tenths of a millimetre and of a pixel). Its buffers are reserved
// in reserve() to [capacities] features; a result with more points is cut at that.
#include <cstdint>
#include <vector>

#include "core/common/bounded_vector.hpp"
#include "core/pipeline/epoch_processor.hpp"
#include "core/wire/epoch_record.hpp"
#include "firmware/cycle/step_context.hpp"
#include "firmware/storage/records.hpp"

namespace firmware::cycle {

class RecordMapper {
 public:
  void reserve(size_t features, const std::string& appliance_id);

  // The accepted features as the results table's rows.
  const std::vector<storage::ResultRow>& result_rows(const core::pipeline::EpochResult& result);
  // The stored epoch c.last as the uplink's summary, stamped now; its points (none when
  // the epoch was not processed).
  const core::wire::EpochSummary& summary(const StepContext& c);
  const std::vector<core::wire::RecordPoint>& points(const StepContext& c);
  // The reference's features and header (the reference's image size and sensors: c.grey
  // and c.meta hold the reference epoch when this is called).
  const std::vector<core::wire::ReferencePoint>& geometry(
      const core::BoundedVector<core::pipeline::ReferenceFeature>& features);
  core::wire::GeometryHeader geometry_header(const StepContext& c) const;

  // The station check as the uplink reports it: flagged = failed, failed or
  // cancelled = not run.
  static core::wire::StationCheck station_check(storage::EpochStatus s);

 private:
  std::vector<storage::ResultRow> rows_;
  core::wire::EpochSummary summary_;
  std::vector<core::wire::RecordPoint> points_;
  std::vector<core::wire::ReferencePoint> geometry_;
};

}  // namespace firmware::cycle
