#pragma once
// ImportStation: the MultiStation of an instrument that is reached only through its exports
// ([instrument] protocol = bundle: a Trimble SX10 writing contract bundles or JobXML jobs to a
// share or USB stick; it has no public serial protocol). It is not motorised and has no
// camera the appliance could trigger: take_image() only lets the cycle wait for the next
// export, the station check is skipped, and ping() answers while the watched directory is
// reachable (a missing mount is Disconnected naming it). Everything else is NotSupported.
#include <filesystem>
#include <string>

#include "hal/instrument/multi_station.hpp"

namespace hal::import {

class ImportStation final : public instrument::MultiStation {
 public:
  explicit ImportStation(const std::filesystem::path& watch_dir) : dir_(watch_dir.string()) {}

  instrument::Capabilities capabilities() const override { return {false, false, false}; }
  const std::string& device() const override { return dir_; }
  core::Result<instrument::InstrumentTime, instrument::InstrumentError> ping() override;
  core::Result<instrument::Angles, instrument::InstrumentError> angles() override;
  core::Result<instrument::PolarMeasurement, instrument::InstrumentError> measure() override;
  core::Status<instrument::InstrumentError> set_station(const instrument::StationSetup& s) override;
  core::Result<instrument::StationSetup, instrument::InstrumentError> station() override;
  core::Status<instrument::InstrumentError> position(const instrument::Angles& a) override;
  core::Status<instrument::InstrumentError> take_image() override { return {}; }

 private:
  core::Error<instrument::InstrumentError> unsupported(const char* what) const;
  std::string dir_;
};

}  // namespace hal::import
