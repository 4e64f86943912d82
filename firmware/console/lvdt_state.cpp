#include "firmware/console/lvdt_state.hpp"

namespace firmware::console {

const char* to_string(LvdtState s) {
  switch (s) {
    case LvdtState::Ok: return "ok";
    case LvdtState::NoProbe: return "no probe";
    case LvdtState::OutOfRange: return "out of range";
    case LvdtState::Timeout: return "timeout";
    case LvdtState::Error: return "error";
  }
  return "error";
}

}  // namespace firmware::console
