rgbdmon_test(firmware_board_test SOURCES linux_board_test.cpp ../../hal/common/pty_serial_shim.cpp
             LIBS firmware_cycle board_linux hal_systemd hal_sim hal_simline hal_geocom_sim hal_lvdt_sim)
add_dependencies(firmware_board_test rgbdmon rgbdmon-sim)
