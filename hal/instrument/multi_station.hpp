#pragma once
// MultiStation: the instrument interface the firmware uses (a motorised total station with
// a telescope camera: Leica MS/TS over GeoCOM, or a simulated one). Angles in radians,
// Hz clockwise from North, V zenith angle; distances and coordinates in metres.
// Errors are InstrumentError with a message naming the device and the RPC.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "core/common/progress_meter.hpp"
#include "core/common/result.hpp"

namespace hal::instrument {

enum class InstrumentError {
  Timeout,           // no (complete) reply, after the retries
  Disconnected,      // the port went away and could not be reopened in time
  Io,                // other port errors
  Protocol,          // garbage / malformed / overlong reply
  BadCrc,            // reply checksum mismatch
  WrongTransaction,  // only replies to other requests arrived
  Busy,              // still TMC_BUSY after the retries
  NoTarget,          // angles measured but no distance (TMC_ANGLE_OK)
  Instrument,        // any other non-OK return code (named in the message)
  NotSupported,      // capability missing (no motor, no camera, no image download)
  Capacity,          // a downloaded file larger than the buffer reserved for it
  Stopped,           // the caller asked a download to stop (its ProgressMeter's observer)
};

struct Capabilities {
  bool motorized = true;
  bool camera = true;
  bool checksum = false;  // replies carry a CRC
  bool image_download = false;  // take_image() leaves the image on the instrument: download_image()
};

struct Angles {
  double hz = 0, v = 0;
};

struct PolarMeasurement {
  double hz = 0, v = 0, slope_distance = 0;
  int32_t rc = 0;  // 0 or a warning after which the values are valid (e.g. 1284)
};

struct StationSetup {
  double e = 0, n = 0, h = 0, instrument_height = 0;
};

// What the instrument says it is (console "instrument ping").
struct InstrumentIdentity {
  std::string serial, name, firmware;  // e.g. "1234567", "MS60", "5.20.3"
};

// An image fetched from the instrument's memory into a caller's buffer.
struct DownloadedImage {
  static constexpr size_t kMaxName = 96;
  std::array<char, kMaxName + 1> name{};  // the file name on the instrument
  size_t size = 0;                        // bytes in the buffer
  std::string_view file() const { return name.data(); }
};

struct InstrumentTime {
  int year = 0, month = 0, day = 0, hour = 0, minute = 0, second = 0;
};

class MultiStation {
 public:
  virtual ~MultiStation() = default;
  virtual Capabilities capabilities() const = 0;
  virtual const std::string& device() const = 0;
  // A cheap round trip (reads the instrument clock).
  virtual core::Result<InstrumentTime, InstrumentError> ping() = 0;
  virtual core::Result<Angles, InstrumentError> angles() = 0;
  // Distance + angles along the current line of sight.
  virtual core::Result<PolarMeasurement, InstrumentError> measure() = 0;
  virtual core::Status<InstrumentError> set_station(const StationSetup& s) = 0;
  virtual core::Result<StationSetup, InstrumentError> station() = 0;
  virtual core::Status<InstrumentError> position(const Angles& a) = 0;
  virtual core::Status<InstrumentError> take_image() = 0;

  // Optional parts (instruments that lack them answer NotSupported).
  virtual core::Result<InstrumentIdentity, InstrumentError> identity() { return not_supported("identity"); }
  // Points precisely at the prism near the current direction (ATR), before measure().
  virtual core::Status<InstrumentError> fine_adjust() { return not_supported("fine adjust"); }
  // The EDM's target: a prism (control points) or none (reflectorless).
  virtual core::Status<InstrumentError> set_prism_target(bool prism) { return not_supported("target type"); }
  // Atmospheric correction of distances from the air's temperature and pressure.
  virtual core::Status<InstrumentError> set_atmosphere(double temperature_c, double pressure_hpa) {
    return not_supported("atmospheric correction");
  }
  // The image the last take_image() stored on the instrument, into `buffer`; then, after
  // the caller verified it, delete_image() removes it there.
  virtual core::Result<DownloadedImage, InstrumentError> download_image(std::span<uint8_t> buffer) {
    return not_supported("image download");
  }
  virtual core::Status<InstrumentError> delete_image(const DownloadedImage& image) { return not_supported("image delete"); }
  // Where download_image() reports how far it got (blocks received of the file's blocks),
  // on the caller's thread; nullptr = nowhere. When the meter's observer says stop, the
  // download is aborted after that block (Stopped). Instruments without a download ignore it.
  virtual void watch_downloads(core::ProgressMeter* meter) {}

 protected:
  core::Error<InstrumentError> not_supported(const char* what) const {
    return {InstrumentError::NotSupported, device() + ": " + what + " not supported"};
  }
};

}  // namespace hal::instrument
