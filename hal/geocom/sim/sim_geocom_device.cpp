#include "hal/geocom/sim/sim_geocom_device.hpp"

#include <algorithm>
#include <cmath>

#include <cstdio>

#include "hal/geocom/codec/geocom_return_code.hpp"
#include "hal/geocom/codec/geocom_rpc.hpp"

namespace hal::geocom::sim {

using core::protocol::FeedState;
using codec::GeoComFrame;
using codec::GeoComRc;

using namespace codec::rpc;

namespace {
constexpr size_t kMaxBlock = 450;          // FTR_MAX_BLOCKSIZE
constexpr double kTargetTolerance = 2e-3;  // rad, half-width of the simulated "beam"

struct Polar {
  double hz, v, dist;
};

Polar polar(const SimStation& s, const std::array<double, 3>& p) {
  const double de = p[0] - s.e, dn = p[1] - s.n, dh = p[2] - (s.h + s.hi);
  const double d = std::sqrt(de * de + dn * dn + dh * dh);
  double hz = std::atan2(de, dn);
  if (hz < 0) hz += 2 * M_PI;
  return {hz, std::acos(dh / d), d};
}

double angular_gap(double hz1, double v1, double hz2, double v2) {
  const double x1 = std::sin(v1) * std::sin(hz1), y1 = std::sin(v1) * std::cos(hz1), z1 = std::cos(v1);
  const double x2 = std::sin(v2) * std::sin(hz2), y2 = std::sin(v2) * std::cos(hz2), z2 = std::cos(v2);
  return std::acos(std::clamp(x1 * x2 + y1 * y2 + z1 * z2, -1.0, 1.0));
}
}  // namespace

SimGeoComDevice::SimGeoComDevice(std::string link_path, SimGeoComScene scene)
    : serial::sim::SimSerialDevice(std::move(link_path)), scene_(std::move(scene)) {}

SimGeoComDevice::~SimGeoComDevice() {
  stop();  // no more faults: the device thread is the one that starts reopen_
  if (reopen_.joinable()) reopen_.join();
  power_off();  // in case reopen_ brought the line back after stop()
}

void SimGeoComDevice::set_fault(GeoComFault f, int count, std::chrono::milliseconds late_by) {
  std::lock_guard lock(state_mu_);
  fault_ = f;
  fault_count_ = count;
  late_by_ = late_by;
}

void SimGeoComDevice::set_fault_filter(uint16_t rpc, int skip) {
  std::lock_guard lock(state_mu_);
  fault_rpc_ = rpc;
  fault_skip_ = skip;
}

void SimGeoComDevice::set_fault_rc(int32_t rc) {
  std::lock_guard lock(state_mu_);
  fault_rc_ = rc;
}

int SimGeoComDevice::requests_of(uint16_t rpc) const {
  std::lock_guard lock(state_mu_);
  auto it = counts_.find(rpc);
  return it == counts_.end() ? 0 : it->second;
}

void SimGeoComDevice::stage_image(std::vector<uint8_t> jpeg) {
  std::lock_guard lock(state_mu_);
  staged_ = std::move(jpeg);
}

size_t SimGeoComDevice::card_files() const {
  std::lock_guard lock(state_mu_);
  return card_.size();
}

SimAtmosphere SimGeoComDevice::atmosphere() const {
  std::lock_guard lock(state_mu_);
  return atmosphere_;
}

int SimGeoComDevice::target_type() const {
  std::lock_guard lock(state_mu_);
  return target_type_;
}

SimGeoComScene SimGeoComDevice::scene() const {
  std::lock_guard lock(state_mu_);
  return scene_;
}

int SimGeoComDevice::requests() const {
  std::lock_guard lock(state_mu_);
  return requests_;
}

int SimGeoComDevice::images() const {
  std::lock_guard lock(state_mu_);
  return images_;
}

void SimGeoComDevice::on_byte(uint8_t b) {
  if (parser_.feed(b) == FeedState::Complete) answer(parser_.frame());
  // Malformed requests are ignored, as a real instrument's COM layer drops them.
}

double SimGeoComDevice::measured_distance() const {
  // The instrument measures along its line of sight.
  if (!distance_measured_) return 0;
  for (const auto& t : scene_.targets) {
    const Polar p = polar(scene_.station, t);
    if (angular_gap(p.hz, p.v, scene_.hz, scene_.v) < kTargetTolerance) return p.dist;
  }
  return 0;
}

bool SimGeoComDevice::fine_adjust(double window) {
  // The ATR: the target nearest the line of sight within half the window, exactly.
  const Polar* best = nullptr;
  Polar p{}, chosen{};
  double gap = window / 2;
  for (const auto& t : scene_.targets) {
    p = polar(scene_.station, t);
    const double g = angular_gap(p.hz, p.v, scene_.hz, scene_.v);
    if (g <= gap) {
      gap = g;
      chosen = p;
      best = &chosen;
    }
  }
  if (!best) return false;
  scene_.hz = best->hz;
  scene_.v = best->v;
  distance_measured_ = false;
  return true;
}

bool SimGeoComDevice::ftr(const GeoComFrame& req, uint16_t trid, bool crc) {
  const auto rc_of = [](GeoComRc c) { return static_cast<int32_t>(c); };
  auto reply = [&](int32_t rc) -> codec::GeoComRequest& { return reply_.begin_reply(0, trid, crc, rc); };
  auto find = [&](int type, std::string_view name) -> int {
    for (size_t i = 0; i < card_.size(); ++i)
      if (card_[i].type == type && card_[i].name == name) return static_cast<int>(i);
    return -1;
  };
  const auto int_at = [&](size_t i) { auto v = req.int_at(i); return v.ok() ? *v : -1; };
  switch (req.rpc) {
    case kFtrSetupList: {
      if (req.size() < 3 || int_at(0) != ftr_card_.device || !req.string_at(2).ok()) { reply(rc_of(GeoComRc::IvParam)); return true; }
      if (listing_ >= 0) { reply(rc_of(GeoComRc::NotOk)); return true; }
      listing_ = 0;
      list_type_ = static_cast<int>(int_at(1));
      reply(0);
      return true;
    }
    case kFtrList: {
      if (listing_ < 0) { reply(rc_of(GeoComRc::FtrMissingSetup)); return true; }
      const long long next = int_at(0);
      if (next == 0) listing_ = 0;
      std::vector<int> of_type;
      for (size_t i = 0; i < card_.size(); ++i)
        if (card_[i].type == list_type_) of_type.push_back(static_cast<int>(i));
      if (of_type.empty()) {  // an empty listing: one entry without a name
        reply(0).add_int(1).add_string("").add_int(0);
        for (int k = 0; k < 7; ++k) reply_.add_byte(0);
        return true;
      }
      if (listing_ >= static_cast<int>(of_type.size())) { reply(rc_of(GeoComRc::FtrInvalidInput)); return true; }
      const CardFile& f = card_[static_cast<size_t>(of_type[static_cast<size_t>(listing_)])];
      ++listing_;
      const bool last = listing_ == static_cast<int>(of_type.size());
      reply(0).add_int(last ? 1 : 0).add_string(f.name).add_int(static_cast<long long>(f.bytes.size()));
      const int m = f.minute;  // hh mm ss cc DD MM YY: 2026-12-01 00:00 plus m minutes
      reply_.add_byte(static_cast<uint8_t>(m / 60 % 24)).add_byte(static_cast<uint8_t>(m % 60)).add_byte(0).add_byte(0);
      reply_.add_byte(static_cast<uint8_t>(1 + m / 1440 % 28)).add_byte(12).add_byte(26);
      return true;
    }
    case kFtrAbortList: listing_ = -1; reply(0); return true;
    case kFtrSetupDownload: {
      auto name = req.string_at(2);
      const long long bs = int_at(3);
      if (req.size() < 4 || int_at(0) != ftr_card_.device || !name.ok()) { reply(rc_of(GeoComRc::IvParam)); return true; }
      if (download_ >= 0) { reply(rc_of(GeoComRc::NotOk)); return true; }
      if (bs <= 0 || bs > static_cast<long long>(kMaxBlock)) { reply(rc_of(GeoComRc::FtrInvalidInput)); return true; }
      const int i = find(static_cast<int>(int_at(1)), *name);
      if (i < 0) { reply(rc_of(GeoComRc::FtrFileAccess)); return true; }
      download_ = i;
      block_size_ = static_cast<size_t>(bs);
      const size_t n = card_[static_cast<size_t>(i)].bytes.size();
      reply(0).add_int(static_cast<long long>((n + block_size_ - 1) / block_size_));
      return true;
    }
    case kFtrDownload: {
      if (download_ < 0) { reply(rc_of(GeoComRc::FtrMissingSetup)); return true; }
      const long long b = int_at(0);
      const auto& bytes = card_[static_cast<size_t>(download_)].bytes;
      const size_t blocks = (bytes.size() + block_size_ - 1) / block_size_;
      if (b == 0) { download_ = -1; reply(0); return true; }  // block 0 aborts
      if (b < 0 || static_cast<size_t>(b) > blocks) { reply(rc_of(GeoComRc::FtrInvalidInput)); return true; }
      const size_t off = static_cast<size_t>(b - 1) * block_size_;
      const size_t n = std::min(block_size_, bytes.size() - off);
      reply(0).add_hex(bytes.data() + off, n).add_int(static_cast<long long>(n));
      return true;
    }
    case kFtrAbortDownload: download_ = -1; reply(0); return true;
    case kFtrDelete: {
      auto name = req.string_at(5);
      if (req.size() < 6 || int_at(0) != ftr_card_.device || !name.ok()) { reply(rc_of(GeoComRc::IvParam)); return true; }
      const int i = find(static_cast<int>(int_at(1)), *name);
      if (i >= 0) {
        card_.erase(card_.begin() + i);
        if (download_ == i) download_ = -1;
        else if (download_ > i) --download_;
      }
      reply(0).add_int(i >= 0 ? 1 : 0);
      return true;
    }
    default: return false;
  }
}

void SimGeoComDevice::drop_line(std::chrono::milliseconds for_how_long) {
  power_off();  // the driver's port sees the hang-up; the link path is gone meanwhile
  if (reopen_.joinable()) reopen_.join();
  reopen_ = std::thread([this, for_how_long] {
    std::this_thread::sleep_for(for_how_long);
    (void)power_on();
  });
}

int32_t SimGeoComDevice::execute(const GeoComFrame& req) {
  constexpr auto kOk = static_cast<int32_t>(GeoComRc::Ok);
  constexpr auto kIvParam = static_cast<int32_t>(GeoComRc::IvParam);
  double p[4];
  auto numbers = [&](size_t n) {
    if (req.size() < n) return false;
    for (size_t i = 0; i < n; ++i) {
      auto v = req.double_at(i);
      if (!v.ok()) return false;
      p[i] = *v;
    }
    return true;
  };
  switch (req.rpc) {
    case 5008: case 2003: case 2107: case 2009: return kOk;
    case 2008:
      if (!numbers(1)) return kIvParam;
      if (p[0] == 1) distance_measured_ = true;
      if (p[0] == 3) distance_measured_ = false;
      return kOk;
    case 17017:
      distance_measured_ = true;
      [[fallthrough]];
    case 2108:
      return measured_distance() > 0 ? kOk : static_cast<int32_t>(GeoComRc::TmcAngleOk);
    case 2010:
      if (!numbers(4)) return kIvParam;
      scene_.station = {p[0], p[1], p[2], p[3]};
      distance_measured_ = false;
      return kOk;
    case 9027:
      if (!numbers(2)) return kIvParam;
      scene_.hz = p[0];
      scene_.v = p[1];
      distance_measured_ = false;
      return kOk;
    case kCamTakeImage: {
      if (!numbers(1) || (p[0] != 0 && p[0] != 1)) return kIvParam;
      ++images_;
      CardFile file;
      char name[32];
      std::snprintf(name, sizeof name, "IMG%05d.jpg", images_);
      file.name = name;
      file.type = p[0] == 1 ? 173 : 171;
      file.bytes = staged_.empty() ? std::vector<uint8_t>{0xFF, 0xD8, 0xFF, 0xD9} : std::move(staged_);
      staged_.clear();
      file.minute = images_;
      card_.push_back(std::move(file));
      return kOk;
    }
    case kAutFineAdjust:
      if (!numbers(2) || p[0] <= 0 || p[1] <= 0) return kIvParam;
      return fine_adjust(std::max(p[0], p[1])) ? kOk : static_cast<int32_t>(GeoComRc::AutNoTarget);
    case kBapSetTargetType:
      if (!numbers(1) || (p[0] != 0 && p[0] != 1)) return kIvParam;
      target_type_ = static_cast<int>(p[0]);
      return kOk;
    case kTmcSetAtmCorr:
      if (!numbers(4) || p[0] <= 0 || p[1] < 300 || p[1] > 1200) return kIvParam;
      atmosphere_ = {p[0], p[1], p[2], p[3]};
      return kOk;
    case kTmcGetAtmCorr: case kCsvGetInstrumentNo: case kCsvGetInstrumentName: case kCsvGetSwVersion: return kOk;
    default: return kIvParam;
  }
}

void SimGeoComDevice::add_values(uint16_t rpc) {
  switch (rpc) {
    case 5008: reply_.add_int(2026).add_byte(12).add_byte(13).add_byte(4).add_byte(5).add_byte(6); break;
    case 2107: reply_.add_double(scene_.hz).add_double(scene_.v); break;
    case 2003:
      reply_.add_double(scene_.hz).add_double(scene_.v).add_double(5e-6).add_int(1000);
      reply_.add_double(0).add_double(0).add_double(5e-6).add_int(1000).add_int(0);
      break;
    case 2108: reply_.add_double(scene_.hz).add_double(scene_.v).add_double(measured_distance()); break;
    case 17017:
      reply_.add_double(scene_.hz).add_double(scene_.v).add_double(measured_distance()).add_int(2);
      break;
    case kTmcGetAtmCorr:
      reply_.add_double(atmosphere_.lambda).add_double(atmosphere_.pressure_hpa);
      reply_.add_double(atmosphere_.dry_c).add_double(atmosphere_.wet_c);
      break;
    case kCsvGetInstrumentNo: reply_.add_int(3012345); break;
    case kCsvGetInstrumentName: reply_.add_string("MS60 (simulated)"); break;
    case kCsvGetSwVersion: reply_.add_int(7).add_int(1).add_int(2); break;
    case 2009:
      reply_.add_double(scene_.station.e).add_double(scene_.station.n).add_double(scene_.station.h);
      reply_.add_double(scene_.station.hi);
      break;
    default: break;
  }
}

void SimGeoComDevice::answer(const GeoComFrame& req) {
  std::unique_lock lock(state_mu_);
  ++requests_;
  ++counts_[static_cast<uint16_t>(req.rpc)];
  GeoComFault fault = GeoComFault::None;
  const bool chosen = fault_rpc_ == 0 || fault_rpc_ == req.rpc;
  if (fault_count_ > 0 && chosen && fault_skip_ > 0) {
    --fault_skip_;
  } else if (fault_count_ > 0 && chosen) {
    fault = fault_;
    --fault_count_;
  }
  const uint16_t trid = req.trid.value_or(0);
  const uint16_t reply_trid = fault == GeoComFault::WrongTrid ? static_cast<uint16_t>(trid + 1) : trid;
  const bool crc = req.had_crc || fault == GeoComFault::BadCrc;
  if (fault == GeoComFault::Busy) {
    reply_.begin_reply(0, reply_trid, crc, static_cast<int32_t>(GeoComRc::TmcBusy));
  } else if (fault == GeoComFault::ComTimedOut) {
    reply_.begin_reply(0, reply_trid, crc, static_cast<int32_t>(GeoComRc::ComTimedOut));
  } else if (fault == GeoComFault::ReturnCode) {
    reply_.begin_reply(0, reply_trid, crc, fault_rc_);
  } else if (fault == GeoComFault::PowerCycle) {
    listing_ = download_ = -1;  // the instrument restarts: its setups are gone, the card stays
  } else if (fault == GeoComFault::WrongRpc) {
    reply_.begin_reply(0, reply_trid, crc, static_cast<int32_t>(GeoComRc::Ok));
    add_values(req.rpc == 5008 ? 2107 : 5008);
  } else if (!ftr(req, reply_trid, crc)) {
    reply_.begin_reply(0, reply_trid, crc, execute(req));
    add_values(req.rpc);
  }
  const auto late = late_by_;
  lock.unlock();

  auto line = reply_.finish();
  if (!line.ok()) return;
  switch (fault) {
    case GeoComFault::Silent: return;
    case GeoComFault::DropLine:
    case GeoComFault::PowerCycle: drop_line(late); return;
    case GeoComFault::BadBlock: {
      std::string s(*line);
      const size_t q = s.find('"');
      if (q != std::string::npos && q + 1 < s.size()) s[q + 1] = 'G';  // not a hex digit
      send(s);
      return;
    }
    case GeoComFault::Garbage: send("\x15#!garbage~\x7f\r\n"); return;
    case GeoComFault::Late: std::this_thread::sleep_for(late); break;
    case GeoComFault::BadCrc: {
      std::string s(*line);
      const size_t last = s.size() - 3;  // the character before "\r\n"
      s[last] = s[last] == '0' ? '1' : '0';
      send(s);
      return;
    }
    default: break;
  }
  send(*line);
}

}  // namespace hal::geocom::sim
