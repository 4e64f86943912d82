#include "hal/import/import_station.hpp"

#include <sys/stat.h>

#include <ctime>

namespace hal::import {

using instrument::InstrumentError;

core::Error<InstrumentError> ImportStation::unsupported(const char* what) const {
  return core::fail(InstrumentError::NotSupported, dir_ + ": " + what + ": not possible with an import-only instrument");
}

core::Result<instrument::InstrumentTime, InstrumentError> ImportStation::ping() {
  struct stat st {};  // not std::filesystem: no path object per ping
  if (::stat(dir_.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    return core::fail(InstrumentError::Disconnected, dir_ + ": the import directory is not reachable");
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  return instrument::InstrumentTime{tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec};
}

core::Result<instrument::Angles, InstrumentError> ImportStation::angles() { return unsupported("angles"); }
core::Result<instrument::PolarMeasurement, InstrumentError> ImportStation::measure() { return unsupported("measure"); }
core::Status<InstrumentError> ImportStation::set_station(const instrument::StationSetup&) {
  return unsupported("set station");
}
core::Result<instrument::StationSetup, InstrumentError> ImportStation::station() { return unsupported("station"); }
core::Status<InstrumentError> ImportStation::position(const instrument::Angles&) { return unsupported("position"); }

}  // namespace hal::import
