#pragma once
// The instrument's errors as the console's: a silent or disconnected instrument is a
// Timeout (the next wake power-cycles it), any other failure a Device error.
#include "firmware/console/appliance_control.hpp"
#include "hal/instrument/multi_station.hpp"

namespace firmware::cycle {

inline console::ControlError from_instrument(hal::instrument::InstrumentError e) {
  using hal::instrument::InstrumentError;
  switch (e) {
    case InstrumentError::Timeout:
    case InstrumentError::Disconnected: return console::ControlError::Timeout;
    default: return console::ControlError::Device;
  }
}

}  // namespace firmware::cycle
