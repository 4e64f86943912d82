# The serial line component: the SerialPort interface and framing (.), the libserialport
# driver (the product's) and the termios driver, sim/ (ptys and the simulated device base),
# test/ (added by tests/CMakeLists.txt).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSERIALPORT REQUIRED IMPORTED_TARGET libserialport)
rgbdmon_module(hal_serial DEPS hal_device hal_clock core_protocol PkgConfig::LIBSERIALPORT)
add_subdirectory(sim)
