cmake_minimum_required(VERSION 3.22)
project(rgbdmon VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(RGBDMON_BUILD_TESTS "Build the unit and integration tests" ON)
option(RGBDMON_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ON)
option(RGBDMON_STRICT "Missing test sources are errors (scripts/build sets this)" OFF)
option(RGBDMON_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(RGBDMON_FUZZ "libFuzzer build (clang; scripts/fuzz): only the parsing core modules, the device codecs and tests/fuzz" OFF)
set(RGBDMON_OPENCV_DIR "" CACHE PATH "Prefix of a minimal OpenCV build (scripts/build-opencv-minimal); empty = system OpenCV")

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(RGBDMON_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(RgbdmonOpenCV)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
include(RgbdmonModule)

# Where the tests look for ../shared (fixtures and the contract); absent = those tests skip.
set(RGBDMON_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder beside the checkout")

if(RGBDMON_FUZZ)
  # The parsers that meet outside bytes, instrumented for coverage and ASan/UBSan; OpenCV
  # (linked by core_io for images) stays uninstrumented. Of hal only the pure device codecs
  # (hal/<device>/codec) and the configuration schema (firmware/config); no drivers, board,
  # other firmware or tests.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  foreach(m common geometry io protocol config console wire)
    add_subdirectory(core/${m})
  endforeach()
  add_subdirectory(hal/geocom/codec)  # pure codecs of the device components (no OS code)
  add_subdirectory(hal/lvdt/codec)
  add_subdirectory(firmware/config)  # the schema on the INI syntax (device settings: header-only)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(core)
add_subdirectory(hal)
add_subdirectory(board)
add_subdirectory(firmware)
include(RgbdmonInstall)
if(RGBDMON_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
