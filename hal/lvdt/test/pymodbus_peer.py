#!/usr/bin/env python3
"""An independent Modbus RTU slave for the LVDT driver test: pymodbus 3.0 (Debian
python3-pymodbus) serving over a pair of pseudo-terminals.

usage: pymodbus_peer.py <link-path> <slave> <value> [<framing>]

pymodbus' serial server opens pty A; pty B is published at <link-path> for the driver
under test; a thread copies bytes between the two masters (a null-modem cable).
pymodbus' line is set to <framing> (8N1 default, 8E1, 8O1, 8N2: parity and stop bits).
Holding and input registers hold <value> in every data type of hal/lvdt:
  0,1   float32, high word first      2      0 (no status flags)
  10    int16  round(value * 1000)     11     uint16 round(value * 100) + 1000
  12,13 int32  round(value * 10000), high word first
  14,15 float32, low word first       16,17  int32 round(value * 10000), low word first
"""
import errno
import os
import select
import struct
import sys
import termios
import threading
import tty

from pymodbus.datastore import ModbusSequentialDataBlock, ModbusServerContext, ModbusSlaveContext
from pymodbus.server import StartSerialServer
from pymodbus.transaction import ModbusRtuFramer

_tcsetattr = termios.tcsetattr


def pty_tcsetattr(fd, when, attributes):
    """termios.tcsetattr as pyserial calls it, on a pty: a pty has no parity bit, its driver
    clears PARENB and glibc's tcsetattr() then says EINVAL (hal/serial/pty_parity.hpp). Both
    ends of the pty agree on every byte, so a PARENB dropped with the rest applied (PARODD
    kept) is accepted, as rgbdmon's serial drivers accept it; anything else is raised."""
    try:
        _tcsetattr(fd, when, attributes)
    except termios.error as e:
        if e.args[0] != errno.EINVAL or not attributes[2] & termios.PARENB:
            raise
        now = termios.tcgetattr(fd)[2]
        if now & termios.PARENB or (now & termios.PARODD) != (attributes[2] & termios.PARODD):
            raise


termios.tcsetattr = pty_tcsetattr  # pyserial (serial.serialposix) calls termios.tcsetattr


def main():
    link, slave, value = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
    framing = sys.argv[4] if len(sys.argv) > 4 else "8N1"
    parity, stopbits = framing[1], int(framing[2])
    master_a, slave_a = os.openpty()
    master_b, slave_b = os.openpty()
    for fd in (slave_a, slave_b):
        tty.setraw(fd)

    def pump():
        while True:
            ready, _, _ = select.select([master_a, master_b], [], [])
            for fd in ready:
                try:
                    data = os.read(fd, 256)
                except OSError:
                    continue
                os.write(master_b if fd == master_a else master_a, data)

    threading.Thread(target=pump, daemon=True).start()

    def publish():
        tmp = link + ".new"
        os.symlink(os.ttyname(slave_b), tmp)
        os.rename(tmp, link)

    threading.Timer(0.3, publish).start()  # once the server has opened pty A
    hi, lo = struct.unpack(">HH", struct.pack(">f", value))
    ihi, ilo = struct.unpack(">HH", struct.pack(">i", round(value * 10000)))
    regs = [0] * 20
    regs[0:3] = [hi, lo, 0]
    regs[10] = struct.unpack(">H", struct.pack(">h", round(value * 1000)))[0]
    regs[11] = round(value * 100) + 1000
    regs[12:14] = [ihi, ilo]
    regs[14:16] = [lo, hi]
    regs[16:18] = [ilo, ihi]
    block = ModbusSequentialDataBlock(0, regs)
    store = ModbusSlaveContext(hr=block, ir=block, zero_mode=True)
    context = ModbusServerContext(slaves={slave: store}, single=False)
    StartSerialServer(context=context, framer=ModbusRtuFramer, port=os.ttyname(slave_a), baudrate=9600,
                      parity=parity, stopbits=stopbits, bytesize=8)


if __name__ == "__main__":
    main()
