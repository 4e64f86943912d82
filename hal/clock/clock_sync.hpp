#pragma once
// The kernel clock's synchronisation state (adjtimex(2) with no modes: a read): whether an
// NTP or PTP daemon disciplines the system clock (STA_UNSYNC clear) and its maximum error.
// One line of text for the console's `status`; Linux only (the boards' kernels).
#include <string>

namespace hal::clock {

// "synchronized (max error 12 ms)", "unsynchronized (no NTP daemon has set it)" or
// "unknown (adjtimex: <errno text>)".
std::string kernel_clock_sync();

}  // namespace hal::clock
