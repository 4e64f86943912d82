#include "hal/clock/clock_sync.hpp"

#include <sys/timex.h>

#include <cerrno>
#include <cstring>

#include "core/common/strings.hpp"

namespace hal::clock {

std::string kernel_clock_sync() {
  timex tx{};
  tx.modes = 0;  // read only
  const int state = ::adjtimex(&tx);
  if (state == -1) return std::string("unknown (adjtimex: ") + std::strerror(errno) + ")";
  if ((tx.status & STA_UNSYNC) || state == TIME_ERROR) return "unsynchronized (no NTP daemon has set it)";
  // maxerror in microseconds (the kernel's bound, grows by 500 ppm while nobody updates it)
  if (tx.maxerror >= 1000000) return core::strprintf("synchronized (max error %.1f s)", double(tx.maxerror) / 1e6);
  return core::strprintf("synchronized (max error %.1f ms)", double(tx.maxerror) / 1e3);
}

}  // namespace hal::clock
