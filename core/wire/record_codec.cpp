#include "core/wire/record_codec.hpp"

#include <limits>

#include "core/common/strings.hpp"
#include "core/wire/cbor_reader.hpp"
#include "core/wire/cbor_writer.hpp"
#include "core/wire/record_fields.hpp"

namespace core::wire {
namespace {

using namespace record_fields;

constexpr uint32_t kSummaryKeys = kCommonKeys | bit(kKeyTime) | bit(kKeyReference) | bit(kKeyStation) |
                                  bit(kKeyLvdt) | bit(kKeyDh) | bit(kKeySignificant) | bit(kKeyAlarm) |
                                  bit(kKeySoftware);
constexpr uint32_t kPointsKeys = kCommonKeys | bit(kKeyReference) | bit(kKeyPoints);
constexpr size_t kFieldsPerPoint = 5;

}  // namespace

void record_id(std::string_view appliance_id, std::string_view epoch_id, RecordKind kind, std::string& out) {
  static constexpr const char* kSuffix[] = {"", "/summary", "/points", "/geometry", "/command"};
  out.assign(appliance_id).append("/").append(epoch_id).append(kSuffix[static_cast<uint8_t>(kind) % 5]);
}

std::string record_id(std::string_view appliance_id, std::string_view epoch_id, RecordKind kind) {
  std::string id;
  record_id(appliance_id, epoch_id, kind, id);
  return id;
}

WireResult<size_t> encode_summary(const EpochSummary& s, std::span<uint8_t> out) {
  if (s.lvdt_count > kMaxLvdt)
    return fail(WireError::BadValue, strprintf("record: %u LVDT readings, at most %zu", s.lvdt_count, kMaxLvdt));
  CborWriter w(out);
  write_common(w, 12, kFormatId, RecordKind::Summary, s.appliance_id, s.epoch_id);
  w.uint(kKeyTime), w.sint(s.time_s);
  w.uint(kKeyReference), w.text(s.reference_epoch);
  w.uint(kKeyStation), w.array(2), w.uint(static_cast<uint8_t>(s.station_check)), w.sint(s.station_residual_um);
  w.uint(kKeyLvdt), w.array(s.lvdt_count);
  for (size_t i = 0; i < s.lvdt_count; ++i) w.array(2), w.text(s.lvdt[i].id), w.sint(s.lvdt[i].reading_um);
  w.uint(kKeyDh), w.array(5), w.uint(s.dh.count), w.sint(s.dh.mean_um), w.sint(s.dh.sd_um), w.sint(s.dh.min_um),
      w.sint(s.dh.max_um);
  w.uint(kKeySignificant), w.uint(s.significant);
  w.uint(kKeyAlarm), w.uint(static_cast<uint8_t>(s.alarm));
  w.uint(kKeySoftware), w.text(s.software_version);
  return w.finish();
}

WireResult<size_t> encode_points(const PointsHeader& h, std::span<const RecordPoint> points,
                                 std::span<uint8_t> out) {
  CborWriter w(out);
  write_common(w, 6, kFormatId, RecordKind::Points, h.appliance_id, h.epoch_id);
  w.uint(kKeyReference), w.text(h.reference_epoch);
  w.uint(kKeyPoints), w.array(kFieldsPerPoint * points.size());
  uint32_t prev = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (i > 0 && p.id <= prev)
      return fail(WireError::BadValue, strprintf("record: point %zu: id %u not above the previous id %u", i, p.id, prev));
    w.uint(i == 0 ? p.id : p.id - prev), w.sint(p.dx_um), w.sint(p.dy_um), w.sint(p.dh_um), w.uint(p.sigma_dh_um);
    prev = p.id;
  }
  return w.finish();
}

WireResult<RecordKind> peek_kind(std::span<const uint8_t> in) {
  CborReader r(in);
  auto pairs = r.read_map("record");
  if (!pairs) return pairs.error();
  auto k0 = r.read_uint("record key");
  if (!k0) return k0.error();
  if (*k0 != kKeyFormat) return fail(WireError::MissingKey, "record: first key is not 0 (format)");
  auto f = r.read_text("key 0 (format)");
  if (!f) return f.error();
  if (auto st = check_format(*f); !st) return st.error();
  auto k1 = r.read_uint("record key");
  if (!k1) return k1.error();
  auto kind = r.read_uint("key 1 (kind)");
  if (!kind) return kind.error();
  if (*k1 != kKeyKind || *kind < 1 || *kind > 4)
    return fail(WireError::BadValue,
                "record: key 1 (kind) is missing or not 1 (summary) / 2 (points) / 3 (geometry) / 4 (command)");
  return static_cast<RecordKind>(*kind);
}

WireStatus decode_summary(std::span<const uint8_t> in, EpochSummary& s) {
  return walk_record(in, RecordKind::Summary, kSummaryKeys, [&](CborReader& r, RecordKey key) -> WireStatus {
    switch (key) {
      case kKeyAppliance: return read_string(r, "key 2 (appliance)", s.appliance_id);
      case kKeyEpoch: return read_string(r, "key 3 (epoch)", s.epoch_id);
      case kKeyTime: {
        auto t = r.read_int("key 4 (time)");
        if (!t) return t.error();
        s.time_s = *t;
        return {};
      }
      case kKeyReference: return read_string(r, "key 5 (reference)", s.reference_epoch);
      case kKeyStation: {
        if (auto st = expect_array(r, "key 6 (station)", 2); !st) return st;
        auto c = read_enum(r, "key 6 (station) status", 3);
        if (!c) return c.error();
        auto res = read_i32(r, "key 6 (station) residual");
        if (!res) return res.error();
        s.station_check = static_cast<StationCheck>(*c);
        s.station_residual_um = *res;
        return {};
      }
      case kKeyLvdt: {
        auto n = r.read_array("key 7 (lvdt)");
        if (!n) return n.error();
        if (*n > kMaxLvdt)
          return fail(WireError::CapacityExceeded, strprintf("record: key 7 (lvdt): %llu readings, at most %zu",
                                                             static_cast<unsigned long long>(*n), kMaxLvdt));
        s.lvdt_count = static_cast<uint8_t>(*n);
        for (size_t i = 0; i < *n; ++i) {
          if (auto st = expect_array(r, "key 7 (lvdt) reading", 2); !st) return st;
          if (auto st = read_string(r, "key 7 (lvdt) id", s.lvdt[i].id); !st) return st;
          auto v = read_i32(r, "key 7 (lvdt) value");
          if (!v) return v.error();
          s.lvdt[i].reading_um = *v;
        }
        return {};
      }
      case kKeyDh: {
        if (auto st = expect_array(r, "key 8 (dh)", 5); !st) return st;
        auto n = read_u32(r, "key 8 (dh) count");
        if (!n) return n.error();
        s.dh.count = *n;
        int32_t* fields[] = {&s.dh.mean_um, &s.dh.sd_um, &s.dh.min_um, &s.dh.max_um};
        for (int32_t* f : fields) {
          auto v = read_i32(r, "key 8 (dh)");
          if (!v) return v.error();
          *f = *v;
        }
        return {};
      }
      case kKeySignificant: {
        auto v = read_u32(r, "key 9 (significant)");
        if (!v) return v.error();
        s.significant = *v;
        return {};
      }
      case kKeyAlarm: {
        auto v = read_enum(r, "key 10 (alarm)", 2);
        if (!v) return v.error();
        s.alarm = static_cast<AlarmState>(*v);
        return {};
      }
      case kKeySoftware: return read_string(r, "key 11 (software)", s.software_version);
      default: return r.skip("key");
    }
  });
}

WireStatus decode_points(std::span<const uint8_t> in, PointsHeader& h,
                         core::BoundedVector<RecordPoint>& points) {
  points.clear();
  return walk_record(in, RecordKind::Points, kPointsKeys, [&](CborReader& r, RecordKey key) -> WireStatus {
    switch (key) {
      case kKeyAppliance: return read_string(r, "key 2 (appliance)", h.appliance_id);
      case kKeyEpoch: return read_string(r, "key 3 (epoch)", h.epoch_id);
      case kKeyReference: return read_string(r, "key 5 (reference)", h.reference_epoch);
      case kKeyPoints: {
        auto n = r.read_array("key 12 (points)");
        if (!n) return n.error();
        if (*n % kFieldsPerPoint)
          return fail(WireError::BadValue, strprintf("record: key 12 (points): %llu integers, not a multiple of 5",
                                                     static_cast<unsigned long long>(*n)));
        if (*n / kFieldsPerPoint > points.capacity())
          return fail(WireError::CapacityExceeded, strprintf("record: key 12 (points): %llu points, capacity %zu",
                                                             static_cast<unsigned long long>(*n / kFieldsPerPoint),
                                                             points.capacity()));
        uint64_t id = 0;
        for (uint64_t i = 0; i < *n / kFieldsPerPoint; ++i) {
          RecordPoint p;
          auto d = r.read_uint("key 12 (points) id delta");
          if (!d) return d.error();
          if (i > 0 && *d == 0)
            return fail(WireError::BadValue, strprintf("record: point %llu: id delta 0 (ids must ascend)",
                                                       static_cast<unsigned long long>(i)));
          id += *d;
          if (id > std::numeric_limits<uint32_t>::max())
            return fail(WireError::BadValue, "record: key 12 (points): point id outside uint32");
          p.id = static_cast<uint32_t>(id);
          int32_t* fields[] = {&p.dx_um, &p.dy_um, &p.dh_um};
          for (int32_t* f : fields) {
            auto v = read_i32(r, "key 12 (points) displacement");
            if (!v) return v.error();
            *f = *v;
          }
          auto sg = read_u32(r, "key 12 (points) sigma");
          if (!sg) return sg.error();
          p.sigma_dh_um = *sg;
          (void)points.try_push(p);  // capacity checked above
        }
        return {};
      }
      default: return r.skip("key");
    }
  });
}

}  // namespace core::wire
