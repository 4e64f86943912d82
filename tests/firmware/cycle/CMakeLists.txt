rgbdmon_test(firmware_cycle_test SOURCES cycle_test.cpp cycle_status_test.cpp LIBS firmware_cycle firmware_console board_sim)
target_include_directories(firmware_cycle_test PRIVATE ${CMAKE_BINARY_DIR}/generated)  # firmware/version.hpp
# The allocation test replaces malloc itself (glibc's __libc_malloc, to count an epoch's
# calls): under ASan the allocator must be ASan's, so the sanitizer build leaves it out (it
# crashed there already when gtest listed its tests after linking).
if(NOT RGBDMON_SANITIZE)
  rgbdmon_test(firmware_cycle_alloc_test SOURCES cycle_alloc_test.cpp ../../bench/alloc_counter.cpp LIBS firmware_cycle board_sim)
endif()
rgbdmon_test(firmware_cycle_limits_test SOURCES step_limits_test.cpp LIBS firmware_cycle board_sim)
# #15 item 1's "Done means": a console session on a pty during an epoch on the sim board.
rgbdmon_test(firmware_console_progress_test SOURCES console_progress_test.cpp LIBS firmware_cycle firmware_console board_sim)
