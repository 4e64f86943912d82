#pragma once
// Encoding and decoding of the rgbdmon/1 records (docs/uplink.md): a CBOR map with small
// integer keys, deterministic (RFC 8949 §4.2), so the same record always has the same
// bytes. Two kinds: the epoch summary (<= 200 bytes) and the per-point displacements
// (a flat array of 5 integers per point, ids delta-coded, ascending).
// Decoders are strict and bounded: keys ascending, required keys present, unknown keys
// skipped, an unknown major version of the format refused with a clear error.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "core/common/bounded_vector.hpp"
#include "core/wire/epoch_record.hpp"
#include "core/wire/wire_error.hpp"

namespace core::wire {

// Map keys of a record.
enum RecordKey : uint8_t {
  kKeyFormat = 0, kKeyKind = 1, kKeyAppliance = 2, kKeyEpoch = 3, kKeyTime = 4,
  kKeyReference = 5, kKeyStation = 6, kKeyLvdt = 7, kKeyDh = 8, kKeySignificant = 9,
  kKeyAlarm = 10, kKeySoftware = 11, kKeyPoints = 12,
  // rgbdmon/1.1 (core/wire/geometry_codec.hpp): reference geometry and office commands
  kKeyGeometry = 13, kKeyImage = 14, kKeyThumbnail = 15, kKeyCommand = 16, kKeyRequest = 17,
  kKeySensors = 18, kKeyLast = kKeySensors,
};

// Encoded length, or BufferFull / BadValue (e.g. point ids not strictly ascending).
WireResult<size_t> encode_summary(const EpochSummary& s, std::span<uint8_t> out);
WireResult<size_t> encode_points(const PointsHeader& h, std::span<const RecordPoint> points,
                                 std::span<uint8_t> out);

// The kind of a record after checking its format id (key 0).
WireResult<RecordKind> peek_kind(std::span<const uint8_t> in);

WireStatus decode_summary(std::span<const uint8_t> in, EpochSummary& s);
// Points are appended to `points` (cleared first); more than its capacity is an error.
WireStatus decode_points(std::span<const uint8_t> in, PointsHeader& h,
                         core::BoundedVector<RecordPoint>& points);

// The record's unique id for duplicate removal: "<appliance>/<epoch>/summary|points|geometry|command".
// The second form writes into `out` (no allocation once its capacity suffices).
std::string record_id(std::string_view appliance_id, std::string_view epoch_id, RecordKind kind);
void record_id(std::string_view appliance_id, std::string_view epoch_id, RecordKind kind, std::string& out);

}  // namespace core::wire
