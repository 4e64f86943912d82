#include "firmware/cycle/record_mapper.hpp"

#include <algorithm>
#include <climits>
#include <cmath>

namespace firmware::cycle {

namespace {

std::int32_t um(double mm) { return std::int32_t(std::lround(std::clamp(mm, -2e6, 2e6) * 1000.0)); }
std::int64_t dmm(double m) { return std::int64_t(std::llround(m * 1e4)); }
std::int32_t dpx(double px) { return std::int32_t(std::lround(std::clamp(px, -1e8, 1e8) * 10.0)); }

}  // namespace

void RecordMapper::reserve(size_t features, const std::string& appliance_id) {
  rows_.reserve(features);
  points_.reserve(features);
  geometry_.reserve(features);
  summary_.appliance_id = appliance_id;
  summary_.software_version = "rgbdmon";
}

const std::vector<storage::ResultRow>& RecordMapper::result_rows(const core::pipeline::EpochResult& result) {
  rows_.clear();
  for (const auto& p : result.points) {
    if (rows_.size() == rows_.capacity()) break;  // capacity: features
    rows_.push_back({p.id, p.ref_u, p.ref_v, p.cur_u, p.cur_v, p.d_mm.x(), p.d_mm.y(), p.d_mm.z(), p.d3d_mm,
                     p.sigma_dh_mm});
  }
  return rows_;
}

core::wire::StationCheck RecordMapper::station_check(storage::EpochStatus s) {
  using core::wire::StationCheck;
  switch (s) {
    case storage::EpochStatus::Flagged: return StationCheck::Failed;
    case storage::EpochStatus::Failed:
    case storage::EpochStatus::Cancelled: return StationCheck::NotRun;
    case storage::EpochStatus::Ok: return StationCheck::Ok;
  }
  return StationCheck::NotRun;
}

const core::wire::EpochSummary& RecordMapper::summary(const StepContext& c) {
  using core::wire::AlarmState;
  const auto& r = c.last.record;
  auto& s = summary_;
  s.epoch_id = std::to_string(r.id);
  s.time_s = c.now_s();
  s.reference_epoch = std::to_string(c.reference_id);
  s.station_check = station_check(c.last.status);
  s.station_residual_um = std::isfinite(c.station_residual_mm) ? um(c.station_residual_mm) : INT32_MAX;
  s.lvdt_count = 0;
  static_assert(hal::lvdt::kMaxChannels <= core::wire::kMaxLvdt);
  for (size_t i = 0; i < c.dev.lvdt_count; ++i)
    if (c.lvdt_mm[i]) s.lvdt[s.lvdt_count++] = {c.dev.lvdt[i].id, um(*c.lvdt_mm[i])};
  s.dh = {};
  if (c.processed) {
    const auto& dh = c.result.dh;
    s.dh = {std::uint32_t(dh.n), um(dh.mean), um(dh.sd), um(dh.min), um(dh.max)};
  }
  s.significant = std::uint32_t(c.last.significant);
  s.alarm = r.alarm ? AlarmState::Alarm : r.significant ? AlarmState::Watch : AlarmState::None;
  return s;
}

const std::vector<core::wire::RecordPoint>& RecordMapper::points(const StepContext& c) {
  points_.clear();
  if (!c.processed) return points_;
  for (const auto& p : c.result.points) {
    if (points_.size() == points_.capacity()) break;
    points_.push_back({std::uint32_t(p.id), um(p.d_mm.x()), um(p.d_mm.y()), um(p.d_mm.z()),
                       std::uint32_t(um(p.sigma_dh_mm))});
  }
  return points_;
}

const std::vector<core::wire::ReferencePoint>& RecordMapper::geometry(
    const core::BoundedVector<core::pipeline::ReferenceFeature>& features) {
  geometry_.clear();
  for (const auto& f : features)
    geometry_.push_back({std::uint32_t(f.id), dmm(f.world.x()), dmm(f.world.y()), dmm(f.world.z()), dpx(f.u), dpx(f.v)});
  return geometry_;
}

core::wire::GeometryHeader RecordMapper::geometry_header(const StepContext& c) const {
  core::wire::GeometryHeader h{c.config.appliance_id, std::to_string(c.reference_id), std::uint32_t(c.grey.cols),
                               std::uint32_t(c.grey.rows)};
  for (const auto& sr : c.meta.sensors)
    if (sr.position && h.sensor_count < h.sensors.size())
      h.sensors[h.sensor_count++] = {sr.id, dmm(sr.position->x()), dmm(sr.position->y()), dmm(sr.position->z())};
  return h;
}

}  // namespace firmware::cycle
