# The serial component's simulated side: Pty (a real pseudo-terminal pair) and
# SimSerialDevice (a thread serving a pty's master byte by byte), the base of the simulated
# devices (hal/geocom/sim, hal/lvdt/sim). Tests and the sim board only, never the product
# (tests/firmware/board ProductBinary.CarriesNoSimulator).
rgbdmon_module(hal_serial_sim DEPS hal_device Threads::Threads)
