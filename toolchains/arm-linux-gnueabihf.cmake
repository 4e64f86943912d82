# Cross build for 32-bit ARM Linux, hard float (Debian armhf: ARMv7-A, VFPv3-D16, Thumb-2)
# with Debian's g++-arm-linux-gnueabihf; tests run under qemu-arm. Usage:
# scripts/cross-build armhf, or
#   cmake -S . -B build-armhf -DCMAKE_TOOLCHAIN_FILE=toolchains/arm-linux-gnueabihf.cmake
# Sysroot choice (RGBDMON_SYSROOT) and search rules: see debian-multiarch.cmake.
set(CMAKE_SYSTEM_PROCESSOR armv7l)
set(RGBDMON_TRIPLET arm-linux-gnueabihf)
set(RGBDMON_QEMU qemu-arm)
# GCC's ARM-only note "parameter passing for argument of type ... changed in GCC 7.1" (-Wpsabi)
# is about linking with code built by GCC < 7.1; everything here is built by GCC 12.
#
# 64-bit off_t and time_t (glibc >= 2.34: _TIME_BITS=64 needs _FILE_OFFSET_BITS=64): the
# project's own code stats files over 2 GiB and keeps times after 2038-01-19 03:14:07 UTC (a
# bridge monitor installed today runs past 2038). Debian 12's armhf libraries are built with
# 32-bit time_t, so every interface the project calls was checked (docs/arm.md, "32-bit ARM";
# tests/arm/abi_test.cpp compares the sizes of the library structs the project embeds, as
# compiled with and without these flags):
#  * glibc: safe, it has both sets of symbols (stat -> __stat64_time64, gmtime_r -> __gmtime64_r).
#  * libstdc++, OpenCV, Eigen, SQLite, libserialport: no time_t, off_t, timespec or struct stat
#    in what the project calls (libstdc++'s to_time_t/from_time_t are inline, so built with
#    these flags; OpenCV's one time_t is inline in persistence.hpp, unused).
#  * libgpiod 1.6: its event and *_wait calls take a struct timespec and would read it as
#    32-bit: the project calls none of them (open, find, request, get/set value, release).
#    A future event API must go through a file built with -U_TIME_BITS -U_FILE_OFFSET_BITS.
#  * mbedTLS 2.28: mbedtls_time_t is time_t, in mbedtls_ssl_session, the session cache and
#    mbedtls_platform_gmtime_r; the project uses none of them, its contexts are the same size.
# What no flag here changes: inside those libraries time is still 32-bit (libstdc++'s
# std::filesystem cannot stat a file stamped after 2038, mbedTLS's certificate dates use a
# 32-bit time(), ...): past 2038 needs a 64-bit-time userland (Debian 13 armhf) or aarch64.
# Changing these flags needs a fresh build directory (CMake keeps CMAKE_CXX_FLAGS in its
# cache); arm32_test's Abi.TimeAndFileOffsetsAre64Bit fails on a build without them.
set(CMAKE_CXX_FLAGS_INIT "-Wno-psabi -D_FILE_OFFSET_BITS=64 -D_TIME_BITS=64")
set(CMAKE_C_FLAGS_INIT "-D_FILE_OFFSET_BITS=64 -D_TIME_BITS=64")
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch.cmake)
