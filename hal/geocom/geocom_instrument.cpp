#include "hal/geocom/geocom_instrument.hpp"

#include <algorithm>
#include <cstring>

#include "core/common/strings.hpp"
#include "hal/geocom/codec/geocom_return_code.hpp"
#include "hal/geocom/codec/geocom_rpc.hpp"
#include "hal/serial/serial_exchange.hpp"

namespace hal::geocom {

using core::fail;
using core::strprintf;
using core::protocol::FeedState;
using codec::GeoComRc;
using core::protocol::ProtocolError;
using device::DeviceError;

namespace {
using namespace codec::rpc;
constexpr uint16_t kGetDateTime = kCsvGetDateTime, kGetAngle5 = kTmcGetAngle5, kDoMeasure = kTmcDoMeasure;
constexpr uint16_t kGetSimpleMea = kTmcGetSimpleMea, kGetStation = kTmcGetStation, kSetStation = kTmcSetStation;
constexpr uint16_t kMakePositioning = kAutMakePositioning, kTakeImage = kCamTakeImage;
constexpr int kInclineAuto = 1, kMeasureDefDist = 1;

bool rc_is(int32_t rc, GeoComRc c) { return rc == static_cast<int32_t>(c); }

InstrumentError from_device(DeviceError e) {
  switch (e) {
    case DeviceError::Timeout: return InstrumentError::Timeout;
    case DeviceError::Disconnected:
    case DeviceError::NotFound:
    case DeviceError::Closed: return InstrumentError::Disconnected;
    default: return InstrumentError::Io;
  }
}
}  // namespace

GeoComInstrument::GeoComInstrument(serial::SerialPort& port, clock::Clock& clock, GeoComConfig config)
    : port_(port), clock_(clock), config_(config) {
  config_.capabilities.checksum = config_.use_crc;
  config_.capabilities.image_download = config_.capabilities.camera && config_.download_images;
}

template <class AddParams>
core::Result<const GeoComInstrument::Frame*, InstrumentError> GeoComInstrument::call(uint16_t rpc, AddParams&& add,
                                                                                     Budget budget) {
  const std::string& dev = port_.path();
  core::Error<InstrumentError> last{InstrumentError::Timeout, {}};
  last_rc_ = 0;
  const int attempts = 1 + std::max(0, budget.retries);
  for (int attempt = 1; attempt <= attempts; ++attempt) {
    trid_ = static_cast<uint16_t>(trid_ % 7 + 1);
    request_.begin(rpc, trid_, config_.use_crc);
    add(request_);
    auto line = request_.finish();
    if (!line.ok()) return fail(InstrumentError::Protocol, dev + ": " + line.message());
    parser_.reset();
    parser_.expect_trid(trid_);
    int wrong = 0;
    const auto bytes = std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(line->data()), line->size());
    auto st = serial::exchange(port_, clock_, bytes, budget.timeout, [&](uint8_t b) {
      const FeedState s = parser_.feed(b);
      if (s == FeedState::Error && parser_.error().code == ProtocolError::WrongTransaction) {
        ++wrong;
        ++dropped_;
        return FeedState::NeedMore;  // a late reply to an earlier request
      }
      return s;
    });
    if (!st.ok()) {
      last = fail(wrong > 0 ? InstrumentError::WrongTransaction : from_device(st.code()),
                  strprintf("GeoCOM RPC %u on %s (attempt %d/%d): %s%s", rpc, dev.c_str(), attempt, attempts,
                            st.message().c_str(),
                            wrong > 0 ? strprintf("; %d replies to other transactions dropped", wrong).c_str() : ""));
      if (last.code == InstrumentError::Io) return last;
      continue;
    }
    if (*st == FeedState::Error) {
      const auto& e = parser_.error();
      return fail(e.code == ProtocolError::BadCrc ? InstrumentError::BadCrc : InstrumentError::Protocol,
                  strprintf("GeoCOM RPC %u on %s: %s", rpc, dev.c_str(), e.message.c_str()));
    }
    const Frame& f = parser_.frame();
    last_rc_ = f.rc;
    const bool busy = f.rc == static_cast<int32_t>(GeoComRc::TmcBusy);
    const bool com_timeout = f.rc == static_cast<int32_t>(GeoComRc::ComTimedOut);
    if (busy || com_timeout) {  // transient: wait and resend
      last = fail(busy ? InstrumentError::Busy : InstrumentError::Timeout,
                  strprintf("GeoCOM RPC %u on %s: %s after %d attempts", rpc, dev.c_str(),
                            codec::geocom_rc_name(f.rc), attempt));
      if (attempt < attempts) clock_.sleep_for(config_.busy_delay);
      continue;
    }
    if (f.comrc != 0)
      return fail(InstrumentError::Instrument, strprintf("GeoCOM RPC %u on %s: COM return code %d (%s)", rpc,
                                                         dev.c_str(), f.comrc, codec::geocom_rc_name(f.comrc)));
    if (f.rc == static_cast<int32_t>(GeoComRc::TmcAngleOk))
      return fail(InstrumentError::NoTarget,
                  strprintf("GeoCOM RPC %u on %s: TMC_ANGLE_OK (angles only, no distance)", rpc, dev.c_str()));
    if (f.rc != 0 && !codec::geocom_measurement_valid(f.rc))
      return fail(InstrumentError::Instrument, strprintf("GeoCOM RPC %u on %s: return code %d (%s)", rpc, dev.c_str(),
                                                         f.rc, codec::geocom_rc_name(f.rc)));
    return &f;
  }
  return last;
}

core::Result<const GeoComInstrument::Frame*, InstrumentError> GeoComInstrument::call(uint16_t rpc) {
  return call(rpc, [](codec::GeoComRequest&) {}, Budget{config_.reply_timeout, config_.retries});
}

core::Status<InstrumentError> GeoComInstrument::doubles(const Frame& f, uint16_t rpc, double* out, size_t n) const {
  if (f.size() < n)
    return fail(InstrumentError::Protocol, strprintf("GeoCOM RPC %u on %s: %zu values, expected %zu", rpc,
                                                     port_.path().c_str(), f.size(), n));
  for (size_t i = 0; i < n; ++i) {
    auto v = f.double_at(i);
    if (!v.ok())
      return fail(InstrumentError::Protocol, strprintf("GeoCOM RPC %u on %s: %s", rpc, port_.path().c_str(),
                                                       v.message().c_str()));
    out[i] = *v;
  }
  return {};
}

core::Result<InstrumentTime, InstrumentError> GeoComInstrument::ping() {
  auto r = call(kGetDateTime);
  if (!r.ok()) return r.error();
  const Frame& f = **r;
  auto year = f.int_at(0);
  InstrumentTime t;
  int* parts[] = {&t.month, &t.day, &t.hour, &t.minute, &t.second};
  if (!year.ok() || f.size() < 6)
    return fail(InstrumentError::Protocol, strprintf("GeoCOM RPC %u on %s: bad date/time reply", kGetDateTime,
                                                     port_.path().c_str()));
  t.year = static_cast<int>(*year);
  for (size_t i = 0; i < 5; ++i) {
    auto b = f.byte_at(i + 1);
    if (!b.ok())
      return fail(InstrumentError::Protocol, strprintf("GeoCOM RPC %u on %s: %s", kGetDateTime, port_.path().c_str(),
                                                       b.message().c_str()));
    *parts[i] = *b;
  }
  return t;
}

core::Result<Angles, InstrumentError> GeoComInstrument::angles() {
  auto r = call(kGetAngle5, [](auto& q) { q.add_int(kInclineAuto); });
  if (!r.ok()) return r.error();
  double v[2];
  if (auto s = doubles(**r, kGetAngle5, v, 2); !s.ok()) return s.error();
  return Angles{v[0], v[1]};
}

core::Result<PolarMeasurement, InstrumentError> GeoComInstrument::measure() {
  if (auto r = call(kDoMeasure, [](auto& q) { q.add_int(kMeasureDefDist).add_int(kInclineAuto); }); !r.ok())
    return r.error();
  auto r = call(kGetSimpleMea, [&](auto& q) { q.add_int(config_.measure_wait_ms).add_int(kInclineAuto); });
  if (!r.ok()) return r.error();
  double v[3];
  if (auto s = doubles(**r, kGetSimpleMea, v, 3); !s.ok()) return s.error();
  return PolarMeasurement{v[0], v[1], v[2], (*r)->rc};
}

core::Status<InstrumentError> GeoComInstrument::set_station(const StationSetup& s) {
  auto r = call(kSetStation,
                [&](auto& q) { q.add_double(s.e).add_double(s.n).add_double(s.h).add_double(s.instrument_height); });
  if (!r.ok()) return r.error();
  return {};
}

core::Result<StationSetup, InstrumentError> GeoComInstrument::station() {
  auto r = call(kGetStation);
  if (!r.ok()) return r.error();
  double v[4];
  if (auto s = doubles(**r, kGetStation, v, 4); !s.ok()) return s.error();
  return StationSetup{v[0], v[1], v[2], v[3]};
}

core::Status<InstrumentError> GeoComInstrument::position(const Angles& a) {
  if (!config_.capabilities.motorized)
    return fail(InstrumentError::NotSupported, port_.path() + ": instrument is not motorised");
  auto r = call(kMakePositioning,
                [&](auto& q) { q.add_double(a.hz).add_double(a.v).add_int(0).add_int(0).add_int(0); });
  if (!r.ok()) return r.error();
  return {};
}

core::Status<InstrumentError> GeoComInstrument::take_image() {
  if (!config_.capabilities.camera)
    return fail(InstrumentError::NotSupported, port_.path() + ": instrument has no camera");
  auto r = call(kTakeImage, [&](auto& q) { q.add_int(config_.camera); });
  if (!r.ok()) return r.error();
  return {};
}

core::Result<InstrumentIdentity, InstrumentError> GeoComInstrument::identity() {
  InstrumentIdentity id;
  auto serial = call(kCsvGetInstrumentNo);
  if (!serial.ok()) return serial.error();
  auto no = (*serial)->int_at(0);
  if (!no.ok())
    return fail(InstrumentError::Protocol, strprintf("GeoCOM RPC %u on %s: %s", kCsvGetInstrumentNo,
                                                     port_.path().c_str(), no.message().c_str()));
  id.serial = std::to_string(*no);
  auto name = call(kCsvGetInstrumentName);
  if (!name.ok()) return name.error();
  auto text = (*name)->string_at(0);
  if (!text.ok())
    return fail(InstrumentError::Protocol, strprintf("GeoCOM RPC %u on %s: %s", kCsvGetInstrumentName,
                                                     port_.path().c_str(), text.message().c_str()));
  id.name = std::string(*text);
  auto sw = call(kCsvGetSwVersion);
  if (!sw.ok()) return sw.error();
  long long v[3];
  for (size_t i = 0; i < 3; ++i) {
    auto n = (*sw)->int_at(i);
    if (!n.ok())
      return fail(InstrumentError::Protocol, strprintf("GeoCOM RPC %u on %s: %s", kCsvGetSwVersion,
                                                       port_.path().c_str(), n.message().c_str()));
    v[i] = *n;
  }
  id.firmware = strprintf("%lld.%lld.%lld", v[0], v[1], v[2]);
  return id;
}

core::Status<InstrumentError> GeoComInstrument::fine_adjust() {
  if (!config_.capabilities.motorized)
    return fail(InstrumentError::NotSupported, port_.path() + ": instrument is not motorised");
  const double w = config_.fine_adjust_window;
  auto r = call(kAutFineAdjust, [&](auto& q) { q.add_double(w).add_double(w).add_int(0); });
  if (!r.ok()) {
    if (rc_is(last_rc_, GeoComRc::AutNoTarget) || rc_is(last_rc_, GeoComRc::AutMultipleTargets))
      return fail(InstrumentError::NoTarget, r.message());
    return r.error();
  }
  return {};
}

core::Status<InstrumentError> GeoComInstrument::set_prism_target(bool prism) {
  auto r = call(kBapSetTargetType, [&](auto& q) { q.add_int(prism ? 0 : 1); });
  if (!r.ok()) return r.error();
  return {};
}

core::Status<InstrumentError> GeoComInstrument::set_atmosphere(double temperature_c, double pressure_hpa) {
  // The EDM's wavelength is the instrument's own: read it (TMC_GetAtmCorr: lambda, pressure,
  // dry, wet) and send it back. Dry and wet temperature alike: without a psychrometer the
  // humidity term is left out (as the instruments' own default does).
  auto get = call(kTmcGetAtmCorr);
  if (!get.ok()) return get.error();
  double lambda = 0;
  if (auto s = doubles(**get, kTmcGetAtmCorr, &lambda, 1); !s.ok()) return s;
  auto r = call(kTmcSetAtmCorr, [&](auto& q) {
    q.add_double(lambda).add_double(pressure_hpa).add_double(temperature_c).add_double(temperature_c);
  });
  if (!r.ok()) return r.error();
  return {};
}

core::Status<InstrumentError> GeoComInstrument::find_newest_image(DownloadedImage& out) {
  const int type = ftr_jpeg_file_type(config_.camera);
  auto setup = [&] {
    return call(kFtrSetupList, [&](auto& q) { q.add_int(config_.ftr_device).add_int(type).add_string(""); });
  };
  auto r = setup();
  if (!r.ok() && rc_is(last_rc_, GeoComRc::NotOk)) {  // a listing left open (e.g. by a killed run)
    (void)call(kFtrAbortList);
    r = setup();
  }
  if (!r.ok()) return r.error();
  // Newest by the modification time (YY MM DD hh mm ss cc compared as one key).
  unsigned long long newest = 0;
  bool found = false;
  core::Status<InstrumentError> result;
  for (int i = 0; i < config_.max_listed_files; ++i) {
    auto e = call(kFtrList, [&](auto& q) { q.add_int(i == 0 ? 0 : 1); });
    if (!e.ok()) {
      result = e.error();
      break;
    }
    const Frame& f = **e;
    auto last = f.int_at(0);
    auto name = f.string_at(1);
    auto size = f.int_at(2);
    uint8_t t[7];
    bool times = f.size() >= 10;
    for (size_t k = 0; times && k < 7; ++k) {
      auto b = f.byte_at(3 + k);
      times = b.ok();
      if (times) t[k] = *b;
    }
    if (!last.ok() || !name.ok() || !size.ok() || !times || *size < 0) {
      result = fail(InstrumentError::Protocol, strprintf("GeoCOM RPC %u on %s: bad file entry %d", kFtrList,
                                                         port_.path().c_str(), i + 1));
      break;
    }
    if (!name->empty()) {
      if (name->size() > DownloadedImage::kMaxName) {
        result = fail(InstrumentError::Capacity, strprintf("%s: image file name longer than %zu characters",
                                                           port_.path().c_str(), DownloadedImage::kMaxName));
        break;
      }
      // t = hh mm ss cc DD MM YY
      const unsigned long long key = ((((((t[6] * 100ull + t[5]) * 100 + t[4]) * 100 + t[0]) * 100 + t[1]) * 100 + t[2]) * 100) + t[3];
      if (!found || key >= newest) {
        newest = key;
        found = true;
        out.name.fill('\0');
        std::memcpy(out.name.data(), name->data(), name->size());
        out.size = static_cast<size_t>(*size);
      }
    }
    if (*last != 0) break;
  }
  (void)call(kFtrAbortList);
  if (!result.ok()) return result;
  if (!found)
    return fail(InstrumentError::Instrument,
                strprintf("%s: no image (FTR file type %d) on memory device %d after CAM_TakeImage",
                          port_.path().c_str(), type, config_.ftr_device));
  return {};
}

core::Result<long long, InstrumentError> GeoComInstrument::setup_download(const DownloadedImage& image) {
  auto setup = [&] {
    return call(kFtrSetupDownload, [&](auto& q) {
      q.add_int(config_.ftr_device).add_int(ftr_jpeg_file_type(config_.camera)).add_string(image.file()).add_int(config_.block_size);
    });
  };
  auto r = setup();
  if (!r.ok() && rc_is(last_rc_, GeoComRc::NotOk)) {  // a download left open: abort it, set up again
    (void)call(kFtrAbortDownload);
    r = setup();
  }
  if (!r.ok()) return r.error();
  auto blocks = (*r)->int_at(0);
  const long long want = (static_cast<long long>(image.size) + config_.block_size - 1) / config_.block_size;
  if (!blocks.ok() || *blocks != want) {
    auto e = fail(InstrumentError::Protocol,
                  strprintf("GeoCOM RPC %u on %s: %s: %s blocks for %zu bytes, expected %lld", kFtrSetupDownload,
                            port_.path().c_str(), image.name.data(), std::string((*r)->raw(0)).c_str(), image.size,
                            want));
    (void)call(kFtrAbortDownload);
    return e;
  }
  return *blocks;
}

core::Status<InstrumentError> GeoComInstrument::download_blocks(DownloadedImage& image, std::span<uint8_t> buffer) {
  auto blocks = setup_download(image);
  if (!blocks.ok()) return blocks.error();
  const size_t bs = static_cast<size_t>(config_.block_size);
  const Budget per_block{config_.block_timeout, config_.block_retries};
  size_t got = 0;
  // Blocks received of the file's blocks, for the watcher; nothing known once it is over.
  struct MeterScope {
    core::ProgressMeter* m;
    ~MeterScope() {
      if (m) m->end();
    }
  } meter{download_meter_};
  if (meter.m) meter.m->begin(static_cast<std::uint64_t>(std::max(*blocks, 0LL)));
  for (long long b = 1; b <= *blocks; ++b) {
    auto r = call(kFtrDownload, [&](auto& q) { q.add_int(b); }, per_block);
    if (!r.ok() && rc_is(last_rc_, GeoComRc::FtrMissingSetup)) {
      // The instrument lost the setup (a power cycle behind a dropped line): set it up again
      // and resume at this block.
      ++resumed_;
      auto again = setup_download(image);
      if (!again.ok()) return again.error();
      r = call(kFtrDownload, [&](auto& q) { q.add_int(b); }, per_block);
    }
    auto abort = [&](core::Error<InstrumentError> e) -> core::Status<InstrumentError> {
      (void)call(kFtrAbortDownload);
      e.message = strprintf("%s: download of %s aborted at block %lld/%lld", e.message.c_str(), image.name.data(), b,
                            *blocks);
      return e;
    };
    if (!r.ok()) return abort(r.error());
    const Frame& f = **r;
    const size_t expect = std::min(bs, image.size - got);
    auto n = f.hex_at(0, buffer.data() + got, expect);
    auto len = f.int_at(1);
    if (!n.ok())
      return abort(fail(InstrumentError::Protocol,
                        strprintf("GeoCOM RPC %u on %s: %s", kFtrDownload, port_.path().c_str(), n.message().c_str())));
    if (!len.ok() || *len != static_cast<long long>(*n) || *n != expect)
      return abort(fail(InstrumentError::Protocol,
                        strprintf("GeoCOM RPC %u on %s: block of %zu bytes (length field %s), expected %zu",
                                  kFtrDownload, port_.path().c_str(), *n, std::string(f.raw(1)).c_str(), expect)));
    got += *n;
    if (meter.m && !meter.m->advance_to(static_cast<std::uint64_t>(b)) && b < *blocks)
      return abort(fail(InstrumentError::Stopped, strprintf("%s: image download stopped by the caller", port_.path().c_str())));
  }
  (void)call(kFtrAbortDownload);  // ends the download sequence (the manual's last step)
  return {};
}

core::Result<DownloadedImage, InstrumentError> GeoComInstrument::download_image(std::span<uint8_t> buffer) {
  if (!config_.capabilities.image_download)
    return fail(InstrumentError::NotSupported, port_.path() + ": image download is off");
  DownloadedImage image;
  if (auto s = find_newest_image(image); !s.ok()) return s.error();
  if (image.size == 0)
    return fail(InstrumentError::Instrument, strprintf("%s: image %s is empty", port_.path().c_str(), image.name.data()));
  if (image.size > buffer.size())
    return fail(InstrumentError::Capacity, strprintf("%s: image %s has %zu bytes, the image buffer %zu (capacities)",
                                                     port_.path().c_str(), image.name.data(), image.size, buffer.size()));
  if (auto s = download_blocks(image, buffer); !s.ok()) return s.error();
  return image;
}

core::Status<InstrumentError> GeoComInstrument::delete_image(const DownloadedImage& image) {
  auto r = call(kFtrDelete, [&](auto& q) {
    q.add_int(config_.ftr_device).add_int(ftr_jpeg_file_type(config_.camera));
    q.add_byte(0).add_byte(0).add_byte(0).add_string(image.file());  // no date limit: this file
  });
  if (!r.ok()) return r.error();
  return {};
}

}  // namespace hal::geocom
