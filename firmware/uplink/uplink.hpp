#pragma once
// Uplink: store-and-forward of epoch results. submit() encodes an epoch's records
// (core/wire rgbdmon/1) and queues them in the Outbox; service() is called on every wake
// of the appliance and drains the outbox over the MqttSession:
//  * the link is brought up only when a record is due (low power), and taken down when
//    nothing more can be sent now and the configured linger time has passed;
//  * outside the daily transmit window (UTC, may cross midnight) only alarms are sent;
//  * records go highest priority first (alarm summaries on rgbdmon/<id>/alarm), then
//    oldest first; each is deleted only after its PUBACK;
//  * any failure defers every due record by an exponential backoff with jitter
//    (base * 2^(failures-1), capped, then uniformly in [d/2, d]) and drops the link;
//    a deferral beyond now + the cap, or a record never tried that was queued at a later
//    time (the clock went back since), is due at once.
// A record's id (appliance/epoch/kind) travels inside the record, so the office drops
// duplicates (QoS 1 delivers at least once).
// Reference geometry (rgbdmon/1.1): submit_geometry() encodes it once into a buffer kept
// for the reference's lifetime and queues it on rgbdmon/<id>/geometry; an office command
// "send geometry" (rgbdmon/<id>/cmd, read by the session while the link is up) with a
// request number not answered before queues the kept bytes again, and they are sent in
// the same session.
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "core/wire/epoch_record.hpp"
#include "firmware/uplink/mqtt_session.hpp"
#include "firmware/uplink/outbox.hpp"

namespace firmware::uplink {

inline constexpr int kAlarmPriority = 10;
inline constexpr int kEpochPriority = 0;

struct UplinkConfig {
  int backoff_base_ms = 5000;
  int backoff_max_ms = 15 * 60 * 1000;
  int linger_ms = 0;          // link stays up this long after the last send
  int window_start_min = 0;   // daily transmit window [start, end) in minutes of the UTC day;
  int window_end_min = 1440;  // start > end crosses midnight; 0..1440 = always
  uint32_t jitter_seed = 1;   // e.g. from the appliance id
  size_t max_points = 20000;  // capacity of a points record (sizes the encode buffer)
  size_t max_thumbnail_bytes = 30000;  // the reference thumbnail of a geometry record (JPEG)
};

class Uplink {
 public:
  Uplink(Outbox& outbox, MqttSession& session, UplinkConfig config);
  // The largest record of an epoch with max_points points: the session's packet buffer
  // must hold it (plus the PUBLISH header and topic).
  static size_t max_record_bytes(size_t max_points);
  // The largest record of any kind (epoch records, geometry with its thumbnail).
  static size_t max_payload_bytes(const UplinkConfig& config);

  // Queues the summary (alarm topic and priority when summary.alarm is Alarm) and, if any,
  // the points. A record already queued (same record id) is not queued twice.
  UplinkStatus submit(const core::wire::EpochSummary& summary,
                      std::span<const core::wire::RecordPoint> points, int64_t now_ms);
  // Encodes the reference geometry into the kept buffer; queue: also queue it now (a
  // reference was just set), else it is only kept for the office's requests.
  UplinkStatus submit_geometry(const core::wire::GeometryHeader& header,
                               std::span<const core::wire::ReferencePoint> points,
                               std::span<const uint8_t> thumbnail_jpeg, int64_t now_ms, bool queue);
  // One wake at now_ms; sends at most max_records. The error of a failed attempt is
  // returned after the records were deferred.
  UplinkStatus service(int64_t now_ms, int max_records = 1 << 30);

  bool in_window(int64_t now_ms) const;
  int64_t sent_total() const { return sent_total_; }
  int consecutive_failures() const { return failures_; }
  // When the broker last acknowledged a record (the now_ms of that service(); 0 = never in
  // this process) and why the last failed attempt failed ("" = none since the last delivery).
  int64_t last_delivery_ms() const { return last_delivery_ms_; }
  const std::string& last_failure() const { return last_failure_; }
  // The last acknowledgement stored in the outbox's database (in an earlier process too;
  // 0 = never): the console's `status`.
  UplinkResult<int64_t> stored_last_delivery_ms() { return outbox_.last_delivery_ms(); }
  // Records in the outbox (sent or not yet due): the console's `status`.
  UplinkResult<int64_t> pending() { return outbox_.pending(); }
  int64_t geometry_requests() const { return geometry_requests_; }  // office requests answered
  // Why the last refused command was refused (undecodable, another appliance's), or empty.
  const std::string& last_command_error() const { return last_command_error_; }

 private:
  UplinkStatus defer(int64_t now_ms, const UplinkStatus& why);
  // A command the session received: a new geometry request queues the kept geometry.
  UplinkStatus handle_command(int64_t now_ms);
  UplinkStatus queue(core::wire::WireResult<size_t> encoded, const core::wire::EpochSummary& s,
                     core::wire::RecordKind kind, const std::string& topic, int priority, int64_t now_ms);

  Outbox& outbox_;
  MqttSession& session_;
  UplinkConfig config_;
  std::vector<uint8_t> encode_buf_;
  std::string epoch_topic_, alarm_topic_, geometry_topic_, record_id_;  // made / reserved once
  std::vector<uint8_t> geometry_buf_;  // the kept geometry record (reserved once)
  size_t geometry_len_ = 0;
  std::string geometry_id_;
  core::wire::Command command_;  // strings reserved once
  uint64_t last_request_ = 0;
  bool answered_any_ = false;
  int64_t geometry_requests_ = 0;
  std::string last_command_error_;
  OutboxRecord record_;
  std::minstd_rand rng_;
  int failures_ = 0;
  int64_t last_activity_ms_ = 0;
  int64_t sent_total_ = 0;
  int64_t last_delivery_ms_ = 0;
  std::string last_failure_;  // reserved once; longer reasons are cut
};

}  // namespace firmware::uplink
