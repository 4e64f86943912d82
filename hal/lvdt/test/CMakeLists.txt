rgbdmon_test(hal_lvdt_codec_test SOURCES codec_test.cpp LIBS hal_lvdt_codec)
rgbdmon_test(hal_lvdt_test SOURCES lvdt_test.cpp wiring_test.cpp
             LIBS hal_lvdt hal_lvdt_sim hal_serial_sim hal_serial hal_clock_sim rgbdmon_pty_serial_shim)
# The comparison with Debian's libmodbus (docs/lvdt.md): a test only, where libmodbus is found.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBMODBUS IMPORTED_TARGET libmodbus)
if(LIBMODBUS_FOUND)
  rgbdmon_test(hal_lvdt_libmodbus_test SOURCES libmodbus_compare_test.cpp
               LIBS hal_lvdt hal_lvdt_sim hal_serial_sim hal_serial hal_clock_sim PkgConfig::LIBMODBUS)
endif()
