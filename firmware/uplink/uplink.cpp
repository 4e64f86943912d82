#include "firmware/uplink/uplink.hpp"

#include <algorithm>
#include <climits>

#include "core/common/strings.hpp"
#include "core/wire/geometry_codec.hpp"
#include "core/wire/record_codec.hpp"

namespace firmware::uplink {

namespace wire = core::wire;

namespace {
constexpr size_t kRecordHeadroom = 256;  // map, ids, strings of a record
constexpr size_t kMaxBytesPerPoint = 25;  // 5 integers of at most 5 bytes (32-bit values)
constexpr size_t kFailureText = 200;  // last_failure(): the reason of a failed attempt, cut there
}  // namespace

Uplink::Uplink(Outbox& outbox, MqttSession& session, UplinkConfig config)
    : outbox_(outbox),
      session_(session),
      config_(config),
      encode_buf_(max_record_bytes(config.max_points)),
      epoch_topic_(session.topic("epoch")),
      alarm_topic_(session.topic("alarm")),
      geometry_topic_(session.topic("geometry")),
      rng_(config.jitter_seed) {
  record_id_.reserve(kRecordHeadroom);
  record_.record_id.reserve(kRecordHeadroom);
  record_.topic.reserve(kRecordHeadroom);
  record_.payload.reserve(max_payload_bytes(config_));
  geometry_buf_.resize(wire::max_geometry_bytes(config_.max_points, config_.max_thumbnail_bytes));
  geometry_id_.reserve(kRecordHeadroom);
  last_failure_.reserve(kFailureText);
  command_.appliance_id.reserve(kRecordHeadroom);
  command_.epoch_id.reserve(kRecordHeadroom);
}

size_t Uplink::max_payload_bytes(const UplinkConfig& c) {
  return std::max(max_record_bytes(c.max_points), wire::max_geometry_bytes(c.max_points, c.max_thumbnail_bytes));
}

UplinkStatus Uplink::submit_geometry(const wire::GeometryHeader& h, std::span<const wire::ReferencePoint> points,
                                     std::span<const uint8_t> thumbnail_jpeg, int64_t now_ms, bool queue) {
  geometry_len_ = 0;
  if (points.size() > config_.max_points || thumbnail_jpeg.size() > config_.max_thumbnail_bytes)
    return core::fail(UplinkError::Encode,
                      core::strprintf("uplink: geometry of epoch %s: %zu points (capacity %zu), thumbnail %zu bytes "
                                      "(at most %zu)", h.epoch_id.c_str(), points.size(), config_.max_points,
                                      thumbnail_jpeg.size(), config_.max_thumbnail_bytes));
  auto n = wire::encode_geometry(h, points, thumbnail_jpeg, geometry_buf_);
  wire::record_id(h.appliance_id, h.epoch_id, wire::RecordKind::Geometry, geometry_id_);
  if (!n) return core::fail(UplinkError::Encode, geometry_id_ + ": " + n.message());
  geometry_len_ = *n;
  if (!queue) return {};
  auto added = outbox_.enqueue(geometry_id_, geometry_topic_, kEpochPriority,
                               std::span<const uint8_t>(geometry_buf_.data(), geometry_len_), now_ms);
  if (!added) return added.error();
  return {};
}

UplinkStatus Uplink::handle_command(int64_t now_ms) {
  std::span<const uint8_t> payload;
  if (!session_.take_command(payload)) return {};
  if (auto st = wire::decode_command(payload, command_); !st)
    return core::fail(UplinkError::Protocol, "uplink: command ignored: " + st.message());
  if (command_.appliance_id != session_.config().appliance_id)
    return core::fail(UplinkError::Protocol, "uplink: command for appliance '" + command_.appliance_id + "' ignored");
  if (command_.code != wire::CommandCode::SendGeometry || (answered_any_ && command_.request == last_request_))
    return {};  // a retained request comes again with every session: answered once
  answered_any_ = true;
  last_request_ = command_.request;
  if (geometry_len_ == 0) return {};  // no reference yet: the geometry goes when one is set
  ++geometry_requests_;
  auto added = outbox_.enqueue(geometry_id_, geometry_topic_, kEpochPriority,
                               std::span<const uint8_t>(geometry_buf_.data(), geometry_len_), now_ms);
  if (!added) return added.error();
  return {};
}

UplinkStatus Uplink::queue(wire::WireResult<size_t> encoded, const wire::EpochSummary& s, wire::RecordKind kind,
                           const std::string& topic, int priority, int64_t now_ms) {
  wire::record_id(s.appliance_id, s.epoch_id, kind, record_id_);
  if (!encoded) return core::fail(UplinkError::Encode, record_id_ + ": " + encoded.message());
  auto added = outbox_.enqueue(record_id_, topic, priority, std::span<const uint8_t>(encode_buf_.data(), *encoded), now_ms);
  if (!added) return added.error();
  return {};
}

size_t Uplink::max_record_bytes(size_t max_points) { return kRecordHeadroom + kMaxBytesPerPoint * max_points; }

UplinkStatus Uplink::submit(const wire::EpochSummary& s, std::span<const wire::RecordPoint> points,
                            int64_t now_ms) {
  if (points.size() > config_.max_points)
    return core::fail(UplinkError::Encode, core::strprintf("uplink: epoch %s has %zu points, capacity %zu",
                                                           s.epoch_id.c_str(), points.size(), config_.max_points));
  const bool alarm = s.alarm == wire::AlarmState::Alarm;
  if (auto st = queue(wire::encode_summary(s, encode_buf_), s, wire::RecordKind::Summary,
                      alarm ? alarm_topic_ : epoch_topic_, alarm ? kAlarmPriority : kEpochPriority, now_ms);
      !st)
    return st;
  if (points.empty()) return {};
  return queue(wire::encode_points({s.appliance_id, s.epoch_id, s.reference_epoch}, points, encode_buf_), s,
               wire::RecordKind::Points, epoch_topic_, kEpochPriority, now_ms);
}

UplinkStatus Uplink::defer(int64_t now_ms, const UplinkStatus& why) {
  ++failures_;
  last_failure_.assign(why.message().data(), std::min(why.message().size(), kFailureText));
  const int shift = std::min(failures_ - 1, 30);
  const int64_t d = std::min<int64_t>(config_.backoff_max_ms, int64_t{config_.backoff_base_ms} << shift);
  const int64_t delay = d / 2 + static_cast<int64_t>(rng_() % static_cast<uint64_t>(d / 2 + 1));
  session_.disconnect();
  if (auto st = outbox_.defer_due(now_ms, now_ms + delay); !st) return st;
  return core::fail(why.code(), core::strprintf("%s (attempt %d failed; retry in %lld ms)", why.message().c_str(),
                                                failures_, static_cast<long long>(delay)));
}

bool Uplink::in_window(int64_t now_ms) const {
  const int minute = static_cast<int>((now_ms / 60000) % 1440);
  const int a = config_.window_start_min, b = config_.window_end_min;
  return a <= b ? (minute >= a && minute < b) : (minute >= a || minute < b);
}

UplinkStatus Uplink::service(int64_t now_ms, int max_records) {
  const int min_priority = in_window(now_ms) ? INT_MIN : kAlarmPriority;
  // No deferral reaches beyond the longest backoff: later ones were set before the clock
  // went back (an appliance restarted with its wall clock behind), and would wait that long.
  if (auto st = outbox_.undefer_after(now_ms + config_.backoff_max_ms, now_ms); !st) return st;
  for (int sent = 0; sent < max_records; ++sent) {
    if (auto st = handle_command(now_ms); !st) last_command_error_ = st.message();  // records go on
    auto due = outbox_.next_due(now_ms, record_, min_priority);
    if (!due) return due.error();
    if (!*due) break;
    if (!session_.connected())
      if (auto st = session_.connect(); !st) return defer(now_ms, st);
    if (auto st = session_.publish(record_.topic, record_.payload); !st) return defer(now_ms, st);
    if (auto st = outbox_.remove(record_.id); !st) return st;
    failures_ = 0;
    last_failure_.clear();
    ++sent_total_;
    last_activity_ms_ = last_delivery_ms_ = now_ms;
    if (auto st = outbox_.delivered(now_ms); !st) return st;
  }
  if (!session_.connected()) return {};
  auto more = outbox_.next_due(now_ms, record_, min_priority);  // anything left to send now?
  if (!more) return more.error();
  if (!*more && now_ms - last_activity_ms_ >= config_.linger_ms) {
    session_.disconnect();
    return {};
  }
  if (auto st = session_.keep_alive(); !st) return defer(now_ms, st);
  return {};
}

}  // namespace firmware::uplink
