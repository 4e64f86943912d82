#pragma once
// A Linux pseudo-terminal carries bytes, not characters on a wire: it has no parity bit.
// The pty driver clears PARENB in every termios it is given (drivers/tty/pty.c,
// pty_set_termios) and keeps PARODD and CSTOPB, and glibc's tcsetattr() reads the
// settings back after TCSETS and reports EINVAL when PARENB did not stick
// (sysdeps/unix/sysv/linux/tcsetattr.c). Both serial drivers set parity through
// tcsetattr (libserialport inside sp_set_parity), so on a pty 8E1 and 8O1 fail with EINVAL
// although both ends of the pty agree on every byte.
//
// parity_dropped_by_pty() tells that case apart from a real failure: fd is a pty (a
// UNIX98 pty slave, or a master), the line shows no PARENB and the rest of the asked
// parity (PARODD for odd, none for even) is what was asked. A real UART that refuses
// parity is never a pty, so its EINVAL stays an error.
#include "hal/serial/serial_port.hpp"

namespace hal::serial {

bool parity_dropped_by_pty(int fd, Parity asked);

}  // namespace hal::serial
