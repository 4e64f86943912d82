# The LVDT component: codec/ (pure Modbus RTU and ASCII line codecs, also in the fuzz
# build), the drivers here, sim/ (the simulated conditioners, for tests and the sim board).
add_subdirectory(codec)
rgbdmon_module(hal_lvdt DEPS hal_lvdt_codec hal_serial hal_clock hal_device)
add_subdirectory(sim)
