rgbdmon_test(hal_serial_test SOURCES serial_test.cpp ../common/pty_serial_shim.cpp
             LIBS hal_serial hal_simline hal_gpio hal_clock)
rgbdmon_test(hal_termios_port_test SOURCES termios_port_test.cpp LIBS hal_serial hal_simline hal_clock)
