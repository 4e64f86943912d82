#pragma once
// The state of one LVDT channel as the console shows it (`lvdt read`, `selftest`): a reading
// (Ok) or why there is none. to_string is the one spelling of each state.
namespace firmware::console {

enum class LvdtState {
  Ok,          // a reading in mm
  NoProbe,     // the conditioner reports no probe on the channel
  OutOfRange,  // the probe is beyond its stroke
  Timeout,     // the conditioner did not answer (LvdtValue::detail says more)
  Error,       // any other fault of the line or the device (LvdtValue::detail says more)
};

const char* to_string(LvdtState s);  // "ok", "no probe", "out of range", "timeout", "error"

}  // namespace firmware::console
