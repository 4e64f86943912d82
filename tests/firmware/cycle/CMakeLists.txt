rgbdmon_test(firmware_cycle_test SOURCES cycle_test.cpp LIBS firmware_cycle)
rgbdmon_test(firmware_cycle_alloc_test SOURCES cycle_alloc_test.cpp ../../bench/alloc_counter.cpp LIBS firmware_cycle)
