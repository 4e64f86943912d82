# The clock component: the Clock interface, the steady clock, clock sync and the RTC wake
# alarm (.), sim/ (SimClock), test/ (added by tests/CMakeLists.txt).
rgbdmon_module(hal_clock DEPS hal_device)
add_subdirectory(sim)
