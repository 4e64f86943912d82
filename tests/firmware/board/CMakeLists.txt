rgbdmon_test(firmware_board_test SOURCES linux_board_test.cpp
             LIBS firmware_cycle board_linux hal_systemd hal_sim hal_serial_sim hal_gpio_sim hal_clock_sim hal_geocom_sim hal_lvdt_sim rgbdmon_pty_serial_shim)
add_dependencies(firmware_board_test rgbdmon rgbdmon-sim)
