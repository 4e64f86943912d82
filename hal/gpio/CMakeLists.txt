# The GPIO component: the GpioLine interface, the libgpiod driver (.), sim/ (the simulated
# chip), test/ (added by tests/CMakeLists.txt).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBGPIOD REQUIRED IMPORTED_TARGET libgpiod)
rgbdmon_module(hal_gpio DEPS hal_device PkgConfig::LIBGPIOD)
add_subdirectory(sim)
