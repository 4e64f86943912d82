rgbdmon_test(firmware_board_test SOURCES linux_board_test.cpp ../../hal/common/pty_serial_shim.cpp LIBS firmware_cycle)
add_dependencies(firmware_board_test rgbdmon)
