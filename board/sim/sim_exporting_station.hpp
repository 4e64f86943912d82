#pragma once
// SimExportingStation: the sim board's multi-station. Every call goes to the real GeoCOM
// driver (talking to the simulated instrument over its pty); after a successful
// CAM_TakeImage the simulated scene renders and scans the current load step and exports the
// epoch bundle into the import directory the way an instrument's export does: written into
// a hidden directory, then renamed into place. The simulated LVDT is set to the step's
// reading (or to a fault state the tests choose).
// With an image card (a SimGeoComDevice: [instrument] image = ftr) the rendered picture is
// staged on the simulated instrument before CAM_TakeImage and left out of the export: the
// export is the MS60's scan export (epoch.json + scan), the image comes over FTR.
#include <cstdint>
#include <filesystem>

#include "hal/geocom/sim/sim_geocom_device.hpp"
#include "hal/instrument/multi_station.hpp"
#include "hal/sim/simulator.hpp"
#include "hal/lvdt/sim/sim_lvdt.hpp"

namespace board::sim {

class SimExportingStation final : public hal::instrument::MultiStation {
 public:
  SimExportingStation(hal::instrument::MultiStation& driver, hal::sim::Simulator& sim, hal::lvdt::sim::SimModbusLvdt& lvdt,
                      std::filesystem::path export_dir, hal::geocom::sim::SimGeoComDevice* image_card = nullptr);

  void set_load_step(int index) { step_ = index; }
  void set_lvdt_fault(hal::lvdt::LvdtStatus s) { lvdt_fault_ = s; }
  int exports() const { return exports_; }
  const hal::sim::EpochReport& last_report() const { return report_; }

  hal::instrument::Capabilities capabilities() const override { return driver_.capabilities(); }
  const std::string& device() const override { return driver_.device(); }
  core::Result<hal::instrument::InstrumentTime, hal::instrument::InstrumentError> ping() override { return driver_.ping(); }
  core::Result<hal::instrument::Angles, hal::instrument::InstrumentError> angles() override { return driver_.angles(); }
  core::Result<hal::instrument::PolarMeasurement, hal::instrument::InstrumentError> measure() override {
    return driver_.measure();
  }
  core::Status<hal::instrument::InstrumentError> set_station(const hal::instrument::StationSetup& s) override {
    return driver_.set_station(s);
  }
  core::Result<hal::instrument::StationSetup, hal::instrument::InstrumentError> station() override {
    return driver_.station();
  }
  core::Status<hal::instrument::InstrumentError> position(const hal::instrument::Angles& a) override {
    return driver_.position(a);
  }
  core::Status<hal::instrument::InstrumentError> take_image() override;
  core::Result<hal::instrument::InstrumentIdentity, hal::instrument::InstrumentError> identity() override {
    return driver_.identity();
  }
  core::Status<hal::instrument::InstrumentError> fine_adjust() override { return driver_.fine_adjust(); }
  core::Status<hal::instrument::InstrumentError> set_prism_target(bool prism) override {
    return driver_.set_prism_target(prism);
  }
  core::Status<hal::instrument::InstrumentError> set_atmosphere(double t, double p) override {
    return driver_.set_atmosphere(t, p);
  }
  core::Result<hal::instrument::DownloadedImage, hal::instrument::InstrumentError> download_image(
      std::span<uint8_t> buffer) override {
    return driver_.download_image(buffer);
  }
  core::Status<hal::instrument::InstrumentError> delete_image(const hal::instrument::DownloadedImage& i) override {
    return driver_.delete_image(i);
  }
  void watch_downloads(core::ProgressMeter* meter) override { driver_.watch_downloads(meter); }

 private:
  hal::instrument::MultiStation& driver_;
  hal::sim::Simulator& sim_;
  hal::lvdt::sim::SimModbusLvdt& lvdt_;  // every channel reads the beam's LVDT
  std::filesystem::path export_dir_;
  hal::geocom::sim::SimGeoComDevice* card_;
  int step_ = 0;
  int exports_ = 0;
  int next_name_ = 0;  // export directory names: epoch-000000, ... (skipping ones that exist)
  hal::lvdt::LvdtStatus lvdt_fault_ = hal::lvdt::LvdtStatus::Ok;
  hal::sim::EpochReport report_;
};

}  // namespace board::sim
