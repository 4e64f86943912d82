# firmware: main, wiring, the epoch cycle, storage, uplink, console. No algorithms.
# Two programs: the product `rgbdmon` (board/linux only: no simulator in it, checked with
# nm by tests/firmware/board) and the SITL-style `rgbdmon-sim` (the same commands, plus
# `simulate` and `run --board sim` with board/sim and the hal/sim scene).
add_subdirectory(config)
add_subdirectory(cycle)
add_subdirectory(uplink)
add_subdirectory(storage)
add_subdirectory(console)
set(RGBDMON_BUILD_TEXT "${CMAKE_BUILD_TYPE}")
if(NOT RGBDMON_BUILD_TEXT)
  set(RGBDMON_BUILD_TEXT "no build type")
endif()
set(RGBDMON_BUILD_TEXT "${RGBDMON_BUILD_TEXT}, ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}, ${CMAKE_SYSTEM_PROCESSOR}")
configure_file(version.hpp.in ${CMAKE_BINARY_DIR}/generated/firmware/version.hpp @ONLY)
# The commit, at every build (not only at configure time), rewritten only when it changes.
set(RGBDMON_COMMIT_HEADER ${CMAKE_BINARY_DIR}/generated/firmware/build_commit.hpp)
add_custom_target(rgbdmon_commit
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${RGBDMON_COMMIT_HEADER}
                          -P ${PROJECT_SOURCE_DIR}/cmake/BuildCommit.cmake
                  BYPRODUCTS ${RGBDMON_COMMIT_HEADER}
                  COMMENT "" VERBATIM)
add_dependencies(firmware_console rgbdmon_commit)
add_subdirectory(commands)
add_subdirectory(simulation)
add_executable(rgbdmon main.cpp)
target_link_libraries(rgbdmon PRIVATE firmware_commands Threads::Threads)
add_executable(rgbdmon-sim sim_main.cpp)
target_link_libraries(rgbdmon-sim PRIVATE firmware_simulation firmware_commands Threads::Threads)
