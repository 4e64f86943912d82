#pragma once
// The results the appliance sends to the office, as plain structs the measurement pipeline
// fills (docs/uplink.md is the schema). Lengths are fixed-point integers in micrometres;
// time is UTC seconds since 1970. Strings are short (ids, versions): within std::string's
// small-buffer (15 chars) they do not touch the heap.
#include <array>
#include <cstdint>
#include <string>

namespace core::wire {

inline constexpr const char* kFormatId = "rgbdmon/1";  // map key 0 of summaries and points
inline constexpr const char* kFormatId11 = "rgbdmon/1.1";  // of the kinds 1.1 added (geometry, command)
inline constexpr int kFormatMajor = 1;
inline constexpr size_t kMaxLvdt = 8;

enum class RecordKind : uint8_t { Summary = 1, Points = 2, Geometry = 3, Command = 4 };
enum class StationCheck : uint8_t { Ok = 0, Warning = 1, Failed = 2, NotRun = 3 };
enum class AlarmState : uint8_t { None = 0, Watch = 1, Alarm = 2 };

struct LvdtReading {
  std::string id;           // sensor id, e.g. "LVDT1"
  int32_t reading_um = 0;   // reading, micrometres
};

// Statistics of the height displacements dh of the accepted points, micrometres.
struct DhStats {
  uint32_t count = 0;
  int32_t mean_um = 0, sd_um = 0, min_um = 0, max_um = 0;
};

struct EpochSummary {
  std::string appliance_id;
  std::string epoch_id;
  int64_t time_s = 0;                  // epoch time, UTC seconds since 1970-01-01
  std::string reference_epoch;
  StationCheck station_check = StationCheck::NotRun;
  int32_t station_residual_um = 0;     // largest control-point residual of the check
  std::array<LvdtReading, kMaxLvdt> lvdt{};
  uint8_t lvdt_count = 0;
  DhStats dh;
  uint32_t significant = 0;            // points whose dh is significant at the configured level
  AlarmState alarm = AlarmState::None;
  std::string software_version;
};

// One point of a points record: a feature's displacement, current minus reference (the
// method's full row is core::displacement::PointDisplacement). Ids are stable across epochs.
struct RecordPoint {
  uint32_t id = 0;
  int32_t dx_um = 0, dy_um = 0, dh_um = 0;
  uint32_t sigma_dh_um = 0;  // propagated 1-sigma of dh
};

// What identifies a points record (the points themselves travel beside it).
struct PointsHeader {
  std::string appliance_id;
  std::string epoch_id;
  std::string reference_epoch;
};

// rgbdmon/1.1: one reference feature's position, for the office's maps and deflection
// lines. World coordinates in units of 0.1 mm (E, N, H of the project's frame; 64-bit: a
// national grid's 512345.678 m is 5,123,456,780), the pixel in the reference image in
// units of 0.1 px.
struct ReferencePoint {
  uint32_t id = 0;
  int64_t e_dmm = 0, n_dmm = 0, h_dmm = 0;
  int32_t u_dpx = 0, v_dpx = 0;
};

// What identifies a geometry record: the reference epoch it describes and the size of its
// image (the thumbnail is that image scaled down; its own size is in the JPEG).
struct SensorPosition {
  std::string id;                       // e.g. "LVDT1"
  int64_t e_dmm = 0, n_dmm = 0, h_dmm = 0;  // world position, 0.1 mm
};

struct GeometryHeader {
  std::string appliance_id;
  std::string epoch_id;      // the reference epoch
  uint32_t image_width = 0, image_height = 0;
  std::array<SensorPosition, kMaxLvdt> sensors{};  // the contact sensors with a position
  uint8_t sensor_count = 0;
};

// rgbdmon/1.1: what the office asks an appliance for on rgbdmon/<id>/cmd.
enum class CommandCode : uint8_t { SendGeometry = 1 };

struct Command {
  std::string appliance_id;  // the addressed appliance (must be this one)
  std::string epoch_id;      // key 3: free text, e.g. the office's time of asking
  CommandCode code = CommandCode::SendGeometry;
  uint64_t request = 0;      // the office's request number: the same number is answered once
};

}  // namespace core::wire
