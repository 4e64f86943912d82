rgbdmon_test(hal_watchdog_test SOURCES watchdog_test.cpp LIBS hal_watchdog hal_clock)
