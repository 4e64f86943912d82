rgbdmon_test(hal_clock_test SOURCES rtc_wake_alarm_test.cpp LIBS hal_clock)
