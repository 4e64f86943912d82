#pragma once
// Trimble JobXML (schema 5.x, shared/fixtures/jobxml/JobXML.xsd): the records of a job that
// an epoch needs, read with the streaming XmlReader, and their mapping to the contract's
// EpochMeta (an SX10 exports its jobs; it has no public serial protocol).
//
// Read from <JOBFile><FieldBook>: PointRecord (Name, Deleted, Grid North/East/Elevation),
// StationRecord (StationName, TheodoliteHeight), BackBearingRecord (OrientationCorrection),
// ImageRecord (StationID, BackBearingID, CameraID, FileName, HorizontalAngle, VerticalAngle,
// Width, Height, SourceX/Y, SourceWidth/Height), CameraRecord (X0, Y0, CK, S0, C0, Z0,
// PixelSizeX/Y, PixelCountX/Y), ScanningRecord (StationID, Type, FileName, NumberOfPoints,
// HorizontalStep, VerticalStep). Everything else is skipped. Angles are decimal degrees.
// A value that does not parse is BadValue naming the element, the record and the line;
// bad XML is Parse (see xml_reader.hpp); more records than kMaxRecords is CapacityExceeded.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/epoch_bundle.hpp"

namespace core::io {

struct JobPoint {
  std::string id, name;
  bool deleted = false;
  std::optional<double> north, east, elevation;  // Grid
};

struct JobStation {
  std::string id, name;
  double theodolite_height = 0;
};

struct JobBackBearing {
  std::string id, station_id;
  double orientation_correction_deg = 0;
};

struct JobCamera {
  std::string id;
  double x0 = 0, y0 = 0, ck = 0;          // sighting axis in the image plane; principal distance
  double s0 = 0, c0_deg = 0, z0_deg = 0;  // projection centre from the instrument origin
  double pixel_size_x = 0, pixel_size_y = 0;
  int pixel_count_x = 0, pixel_count_y = 0;
};

struct JobImage {
  std::string id, time, station_id, back_bearing_id, camera_id, file;
  double hz_deg = 0, v_deg = 0;  // sighting direction (circle readings)
  int width = 0, height = 0;
  int source_x = 0, source_y = 0, source_width = 0, source_height = 0;  // 0 = the whole sensor
};

struct JobScan {
  std::string id, time, station_id, type, file;
  long long points = 0;
  double hz_step_deg = 0, v_step_deg = 0;
};

struct JobXml {
  static constexpr size_t kMaxRecords = 4096;  // per kind
  std::string job_name, version;
  std::vector<JobPoint> points;
  std::vector<JobStation> stations;
  std::vector<JobBackBearing> back_bearings;
  std::vector<JobCamera> cameras;
  std::vector<JobImage> images;
  std::vector<JobScan> scans;
};

// Parses a JobXML document given in chunks of any size (the reader is streaming); `source`
// names it in messages.
class JobXmlParser {
 public:
  explicit JobXmlParser(std::string source);
  ~JobXmlParser();
  IoStatus feed(std::string_view bytes);
  IoResult<JobXml> finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reads a .jxl file (at most 64 MiB) through JobXmlParser.
IoResult<JobXml> read_jobxml(const std::filesystem::path& file);

// The epoch of a job: its last ImageRecord with the CameraRecord it names, the station
// setup it was taken from (the station point's Grid + TheodoliteHeight; x = East, y = North,
// h = Elevation) and that station's last ScanningRecord. The camera is the contract's
// pixel-angle model: pixel angle atan(PixelSize / CK) (square pixels), principal point at
// the sighting axis (the sensor centre + X0, Y0 in PixelSize units, into the image's crop
// SourceX/Y/Width/Height), principal angles = the image's sighting direction (+ the back
// bearing's orientation correction), camera centre = station + S0 along (Hz + C0, V + Z0).
// File names are resolved against dir; epoch id = dir's name. MissingKey names the record
// that is absent ("no ImageRecord", "CameraRecord 0000004a"); the files must exist.
IoResult<EpochMeta> jobxml_epoch_meta(const JobXml& job, const std::filesystem::path& dir);

}  // namespace core::io
