#pragma once
// SimGeoComDevice: a simulated GeoCOM total station behind a real pty, speaking the real
// ASCII bytes. It answers, from a small scene (station, telescope direction, target points):
//   5008  CSV_GetDateTime        -> year,'MM','DD','hh','mm','ss'
//   2003  TMC_GetAngle1 [mode]   -> hz,v,acc,time,cross,length,inc_acc,inc_time,face
//   2107  TMC_GetAngle5 [mode]   -> hz,v
//   2008  TMC_DoMeasure [cmd,mode]  (cmd 1 DEFDIST measures, 3 CLEAR clears)
//   2108  TMC_GetSimpleMea [wait,mode] -> hz,v,slope distance (TMC_ANGLE_OK + 0 when no
//         distance was measured or no target is within 2 mrad of the line of sight)
//   17017 BAP_MeasDistanceAngle [distmode] -> hz,v,dist,distmode
//   2009  TMC_GetStation -> E,N,H,hi    2010 TMC_SetStation [E,N,H,hi]
//   9027  AUT_MakePositioning [hz,v,posmode,atrmode,0]   23623 CAM_TakeImage [camera]
//   9037  AUT_FineAdjust [width,height,0]: turns onto the target nearest the line of sight
//         within the window (AUT_NO_TARGET when none)
//   17021 BAP_SetTargetType [0 prism | 1 none]
//   2029  TMC_GetAtmCorr -> lambda,pressure,dry,wet   2028 TMC_SetAtmCorr [the same]
//   5003  CSV_GetInstrumentNo -> serial  5004 CSV_GetInstrumentName -> "name"
//   5034  CSV_GetSWVersion -> release,version,subversion
//   FTR (the image card): CAM_TakeImage stores the staged picture (stage_image(); else a
//   few placeholder bytes) as IMG<n>.jpg with file type 171 (camera 0) or 173 (camera 1).
//   23306 FTR_SetupList [device,type,path]  23307 FTR_List [next] -> last,"name",size,
//   'hh','mm','ss','cc','DD','MM','YY'   23308 FTR_AbortList
//   23303 FTR_SetupDownload [device,type,"name",blocksize<=450] -> blocks
//   23304 FTR_Download [block from 1] -> "hex",bytes   23305 FTR_AbortDownload
//   23309 FTR_Delete [device,type,'DD','MM','YY',"name"] -> files deleted
//   A second setup while one is active is GRC_NOTOK (26), a download or list without a
//   setup FTR_MISSINGSETUP, an unknown file FTR_FILEACCESS, a block size over 450
//   FTR_INVALIDINPUT. Only the memory device of the configuration (SimFtrCard) has files.
// Parameter lists as documented by GeoComPy (MrClock8163/GeoComPy, src/geocompy/tps1200p/
// tmc.py, aut.py, bap.py; vivatps/cam.py). Other RPCs get GRC_IVPARAM. Angles in radians,
// Hz clockwise from North, V zenith angle; the tilt axis is at station H + hi.
// Replies echo the request's transaction id, and carry a CRC when the request had one.
// Faults for tests, each for the next `count` replies: silence, garbage, late (by
// late_by), a different transaction id, a corrupted CRC, TMC_BUSY, GRC_COM_TIMEDOUT, the
// reply to another RPC (the request's transaction id, rc OK, the values of CSV_GetDateTime,
// or of TMC_GetAngle5 when the request was CSV_GetDateTime; the request is not executed),
// for the line: DropLine (no answer, the pty vanishes for late_by and comes back, the
// instrument keeps its state), PowerCycle (the same, and the instrument forgets its FTR
// setups), BadBlock (a non-hex digit in an FTR_Download block), ReturnCode (rc = the one
// given to set_fault_rc(), no values). set_fault_filter() limits faults to one RPC, after
// skipping its first `skip` requests.
#include <array>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "hal/geocom/codec/geocom_parser.hpp"
#include "hal/geocom/codec/geocom_request.hpp"
#include "hal/serial/sim/sim_serial_device.hpp"

namespace hal::geocom::sim {

struct SimStation {
  double e = 0, n = 0, h = 0, hi = 0;
};

struct SimGeoComScene {
  SimStation station;
  double hz = 0, v = 1.5707963267948966;  // telescope direction
  std::vector<std::array<double, 3>> targets;  // world E, N, H
};

enum class GeoComFault {
  None, Silent, Garbage, Late, WrongTrid, BadCrc, Busy, ComTimedOut, WrongRpc,
  DropLine, PowerCycle, BadBlock, ReturnCode,
};

struct SimAtmosphere {
  double lambda = 0.658e-6, pressure_hpa = 1013.25, dry_c = 12, wet_c = 12;
};

struct SimFtrCard {
  int device = 4;  // the FTR_DEVICETYPE the images are on (4 = SD card)
};

class SimGeoComDevice final : public serial::sim::SimSerialDevice {
 public:
  SimGeoComDevice(std::string link_path, SimGeoComScene scene);
  ~SimGeoComDevice() override;

  void set_fault(GeoComFault f, int count = 1, std::chrono::milliseconds late_by = std::chrono::milliseconds(0));
  void set_fault_filter(uint16_t rpc, int skip = 0);  // rpc 0 = every request
  void set_fault_rc(int32_t rc);
  SimGeoComScene scene() const;
  int requests() const;  // well-formed requests received
  int images() const;
  int requests_of(uint16_t rpc) const;  // of one RPC
  // The picture the next CAM_TakeImage stores on the card (the simulated camera's).
  void stage_image(std::vector<uint8_t> jpeg);
  size_t card_files() const;
  SimAtmosphere atmosphere() const;
  int target_type() const;  // BAP_SetTargetType's last value, -1 before

 protected:
  void on_byte(uint8_t b) override;

 private:
  void answer(const codec::GeoComFrame& req);
  // Under state_mu_: applies a request to the scene and returns its rc; then add_values()
  // appends the reply's values of that RPC after the rc.
  int32_t execute(const codec::GeoComFrame& req);
  void add_values(uint16_t rpc);
  double measured_distance() const;  // 0 = none
  // FTR RPCs: the reply (begin_reply included) from the card and the list/download setups.
  bool ftr(const codec::GeoComFrame& req, uint16_t trid, bool crc);
  bool fine_adjust(double window);  // false: no target in the window
  void drop_line(std::chrono::milliseconds for_how_long);

  struct CardFile {
    std::string name;
    int type = 171;
    std::vector<uint8_t> bytes;
    int minute = 0;  // modification time: minutes since the card was formatted
  };
  std::vector<CardFile> card_;
  std::vector<uint8_t> staged_;
  int listing_ = -1;       // next FTR_List entry, -1 = no listing set up
  int list_type_ = 0;
  int download_ = -1;      // card index being downloaded, -1 = none
  size_t block_size_ = 0;
  int target_type_ = -1;
  SimAtmosphere atmosphere_;
  SimFtrCard ftr_card_;
  uint16_t fault_rpc_ = 0;
  int fault_skip_ = 0;
  int32_t fault_rc_ = 0;
  std::map<uint16_t, int> counts_;  // requests per RPC
  std::thread reopen_;
  codec::GeoComParser parser_{codec::GeoComKind::Request};
  codec::GeoComRequest reply_;
  mutable std::mutex state_mu_;  // guards everything below
  SimGeoComScene scene_;
  bool distance_measured_ = false;
  GeoComFault fault_ = GeoComFault::None;
  int fault_count_ = 0;
  std::chrono::milliseconds late_by_{0};
  int requests_ = 0, images_ = 0;
};

}  // namespace hal::geocom::sim
