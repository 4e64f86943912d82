rgbdmon_test(hal_serial_test SOURCES serial_test.cpp
             LIBS hal_serial hal_serial_sim hal_gpio hal_gpio_sim hal_clock_sim rgbdmon_pty_serial_shim)
rgbdmon_test(hal_termios_port_test SOURCES termios_port_test.cpp LIBS hal_serial hal_serial_sim hal_clock)
