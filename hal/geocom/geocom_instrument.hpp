#pragma once
// GeoComInstrument: MultiStation over Leica GeoCOM ASCII RPC on a SerialPort.
// Each call: a fresh transaction id (cycling 1..7: it only has to differ between
// consecutive requests), optional CRC, one request line, then
// reply bytes are fed to codec::GeoComParser until the reply with that id comes.
//  * replies with another transaction id (late answers to earlier requests) are dropped;
//    if only those arrive the call fails with WrongTransaction;
//  * no reply within reply_timeout, or a lost port: resend (up to `retries` more times);
//  * rc TMC_BUSY or GRC_COM_TIMEDOUT: wait busy_delay and resend (same budget);
//  * garbage, overlong line, bad CRC: fail at once (the next call flushes and starts clean).
// RPCs and parameters used (GeoComPy, MrClock8163/GeoComPy: tps1200p/tmc.py, aut.py,
// vivatps/cam.py; CSV_GetDateTime from the manual example in shared/fixtures/README.md):
//   CSV_GetDateTime 5008 ()                      -> year,'MM','DD','hh','mm','ss'
//   TMC_GetAngle5 2107 (inclination mode)        -> hz, v
//   TMC_DoMeasure 2008 (command 1 = DEFDIST, inclination mode)
//   TMC_GetSimpleMea 2108 (wait ms, inclination mode) -> hz, v, slope distance
//   TMC_GetStation 2009 () -> E, N, H, hi;  TMC_SetStation 2010 (E, N, H, hi)
//   AUT_MakePositioning 9027 (hz, v, posmode 0, atrmode 0, 0)
//   CAM_TakeImage 23623 (camera: 0 overview, 1 telescope)
//   CSV_GetInstrumentNo 5003 -> serial;  CSV_GetInstrumentName 5004 -> "name";
//   CSV_GetSWVersion 5034 -> release, version, subversion
//   AUT_FineAdjust 9037 (search width hz, height v [rad], 0);  BAP_SetTargetType 17021 (0 prism, 1 none)
//   TMC_SetAtmCorr 2028 (wavelength [m], pressure [mbar], dry temp, wet temp [deg C]);
//     the wavelength is the instrument's own (TMC_GetAtmCorr) unless configured
// Image download (GeoComPy geo/ftr.py; DMPACK's FTR constants), after CAM_TakeImage:
//   FTR_SetupList 23306 (device, file type, "")  FTR_List 23307 (next 0|1) -> last, "name",
//     size, 'hh','mm','ss','cc','DD','MM','YY'   FTR_AbortList 23308
//   FTR_SetupDownload 23303 (device, file type, "name", block size) -> number of blocks
//   FTR_Download 23304 (block, from 1) -> "hex", bytes   FTR_AbortDownload 23305
//   FTR_Delete 23309 (device, file type, '00','00','00', "name") -> files deleted
// The newest file of the camera's JPEG type is the image. A block comes with its own reply
// timeout and retries; after a dropped line the same block is asked again, and when the
// instrument lost the setup meanwhile (FTR_MISSINGSETUP, e.g. it was power-cycled) the
// download is set up again and resumes at that block. Any other failure aborts the
// download (FTR_AbortDownload) and names the file, the block and the return code.
// Inclination mode 1 = automatic.
#include <chrono>
#include <span>

#include "hal/geocom/codec/geocom_parser.hpp"
#include "hal/geocom/codec/geocom_request.hpp"
#include "hal/clock/clock.hpp"
#include "hal/instrument/multi_station.hpp"
#include "hal/serial/serial_port.hpp"

namespace hal::geocom {

using instrument::Angles;
using instrument::Capabilities;
using instrument::DownloadedImage;
using instrument::InstrumentIdentity;
using instrument::InstrumentError;
using instrument::InstrumentTime;
using instrument::PolarMeasurement;
using instrument::StationSetup;

struct GeoComConfig {
  std::chrono::milliseconds reply_timeout{2000};
  int retries = 2;                            // extra attempts on timeout / busy / lost port
  std::chrono::milliseconds busy_delay{100};  // wait before resending after TMC_BUSY / COM_TIMEDOUT
  int measure_wait_ms = 3000;                 // TMC_GetSimpleMea's wait for the EDM
  bool use_crc = false;
  Capabilities capabilities{};
  int camera = 0;                      // CAM_TakeImage's camera: 0 overview, 1 telescope
  bool download_images = true;         // fetch the image over FTR (capabilities().image_download)
  int ftr_device = 4;                  // FTR_DEVICETYPE: 0 internal, 1 CF card, 4 SD card
  int block_size = 450;                // bytes per FTR_Download block (FTR_MAX_BLOCKSIZE = 450)
  std::chrono::milliseconds block_timeout{3000};
  int block_retries = 3;               // extra attempts per block (dropped line, no answer)
  int max_listed_files = 4096;         // FTR_List entries looked at, at most
  double fine_adjust_window = 0.0175;  // rad (1 degree) square searched by AUT_FineAdjust
};

// FTR_FILETYPE of a camera's JPEG images (GeoComPy gcdata.File: 171 overview, 173 telescope).
constexpr int ftr_jpeg_file_type(int camera) { return camera == 1 ? 173 : 171; }

class GeoComInstrument final : public instrument::MultiStation {
 public:
  GeoComInstrument(serial::SerialPort& port, clock::Clock& clock, GeoComConfig config);

  Capabilities capabilities() const override { return config_.capabilities; }
  const std::string& device() const override { return port_.path(); }
  core::Result<InstrumentTime, InstrumentError> ping() override;
  core::Result<Angles, InstrumentError> angles() override;
  core::Result<PolarMeasurement, InstrumentError> measure() override;
  core::Status<InstrumentError> set_station(const StationSetup& s) override;
  core::Result<StationSetup, InstrumentError> station() override;
  core::Status<InstrumentError> position(const Angles& a) override;
  core::Status<InstrumentError> take_image() override;
  core::Result<InstrumentIdentity, InstrumentError> identity() override;
  core::Status<InstrumentError> fine_adjust() override;
  core::Status<InstrumentError> set_prism_target(bool prism) override;
  core::Status<InstrumentError> set_atmosphere(double temperature_c, double pressure_hpa) override;
  core::Result<DownloadedImage, InstrumentError> download_image(std::span<uint8_t> buffer) override;
  core::Status<InstrumentError> delete_image(const DownloadedImage& image) override;
  void watch_downloads(core::ProgressMeter* meter) override { download_meter_ = meter; }

  int dropped_replies() const { return dropped_; }  // replies to other transactions
  int resumed_downloads() const { return resumed_; }  // FTR setups renewed after a lost line

 private:
  using Frame = codec::GeoComFrame;
  // Sends one RPC (params added by add(req)) and returns its reply with rc OK or a
  // warning; other rcs are errors. The frame is valid until the next call.
  struct Budget {
    std::chrono::milliseconds timeout;
    int retries;
  };
  template <class AddParams>
  core::Result<const Frame*, InstrumentError> call(uint16_t rpc, AddParams&& add, Budget budget);
  template <class AddParams>
  core::Result<const Frame*, InstrumentError> call(uint16_t rpc, AddParams&& add) {
    return call(rpc, add, Budget{config_.reply_timeout, config_.retries});
  }
  core::Result<const Frame*, InstrumentError> call(uint16_t rpc);
  // FTR steps of download_image().
  core::Status<InstrumentError> find_newest_image(DownloadedImage& out);
  core::Result<long long, InstrumentError> setup_download(const DownloadedImage& image);
  core::Status<InstrumentError> download_blocks(DownloadedImage& image, std::span<uint8_t> buffer);
  // n doubles from the reply's values, or a Protocol error naming the RPC.
  core::Status<InstrumentError> doubles(const Frame& f, uint16_t rpc, double* out, size_t n) const;

  serial::SerialPort& port_;
  clock::Clock& clock_;
  GeoComConfig config_;
  core::ProgressMeter* download_meter_ = nullptr;  // blocks received / blocks (watch_downloads)
  codec::GeoComRequest request_;
  codec::GeoComParser parser_{codec::GeoComKind::Reply};
  uint16_t trid_ = 0;
  int dropped_ = 0, resumed_ = 0;
  int32_t last_rc_ = 0;  // the rc of the last reply (0 when none came)
};

}  // namespace hal::geocom
