#include "board/sim/sim_exporting_station.hpp"

#include <cstdio>
#include <vector>

#include "hal/sim/simulation_scope.hpp"

namespace board::sim {

namespace fs = std::filesystem;
using hal::instrument::InstrumentError;

SimExportingStation::SimExportingStation(hal::instrument::MultiStation& driver, hal::sim::Simulator& sim,
                                         hal::lvdt::sim::SimModbusLvdt& lvdt, fs::path export_dir,
                                         hal::geocom::sim::SimGeoComDevice* image_card)
    : driver_(driver), sim_(sim), lvdt_(lvdt), export_dir_(std::move(export_dir)), card_(image_card) {}

core::Status<InstrumentError> SimExportingStation::take_image() {
  if (!card_)
    if (auto st = driver_.take_image(); !st) return st;
  const hal::sim::SimulationScope sim_scope;  // the simulated instrument's export
  const int loads = int(sim_.config().loads_mm.size());
  const int index = loads ? step_ % loads : 0;
  char name[32];
  std::error_code ec;
  do  // a new name, as an instrument gives each export (not one a killed run left there)
    std::snprintf(name, sizeof name, "epoch-%06d", next_name_++);
  while (fs::exists(export_dir_ / name, ec));
  const fs::path partial = export_dir_ / (std::string(".") + name), final_dir = export_dir_ / name;
  fs::create_directories(partial, ec);
  auto rep = sim_.write_epoch(index, partial);
  if (!rep) return core::fail(InstrumentError::Instrument, "simulated export: " + rep.message());
  if (card_) {  // the picture goes onto the instrument's card; the export keeps epoch.json + scan
    for (const char* name : {"image.jpg", "image.png"}) {
      const fs::path image = partial / name;
      if (!fs::exists(image, ec)) continue;
      std::vector<uint8_t> bytes(size_t(fs::file_size(image, ec)));
      if (FILE* f = std::fopen(image.c_str(), "rb")) {
        bytes.resize(std::fread(bytes.data(), 1, bytes.size(), f));
        std::fclose(f);
      }
      card_->stage_image(std::move(bytes));
      fs::remove(image, ec);
    }
    if (auto st = driver_.take_image(); !st) {
      fs::remove_all(partial, ec);
      return st;
    }
  }
  fs::rename(partial, final_dir, ec);
  if (ec) return core::fail(InstrumentError::Io, "simulated export: " + final_dir.string() + ": " + ec.message());
  report_ = *rep;
  ++exports_;
  for (size_t i = 0; i < lvdt_.channel_count(); ++i) {
    if (lvdt_fault_ == hal::lvdt::LvdtStatus::Ok) lvdt_.state(i).set(rep->lvdt_mm);
    else lvdt_.state(i).set(0, lvdt_fault_);
  }
  return {};
}

}  // namespace board::sim
