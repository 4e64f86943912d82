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
# 64-bit off_t and time_t (glibc >= 2.34: _TIME_BITS=64 needs _FILE_OFFSET_BITS=64): files over
# 2 GiB are stat'ed and mapped, and times after 2038-01-19 03:14:07 UTC work; a bridge monitor
# installed today runs past 2038. Debian 12's armhf libraries are built with 32-bit time_t and
# off_t, so every library interface the project calls was checked (docs/arm.md, "32-bit ARM"):
#  * glibc: safe, it has both sets of symbols (stat -> __stat64_time64, ...).
#  * libstdc++: its interface has no time_t/off_t (chrono durations are int64; to_time_t and
#    from_time_t are inline, so compiled with these flags); std::filesystem stats inside.
#  * OpenCV, Eigen, SQLite, libserialport: no time_t, off_t, timespec or struct stat in what the
#    project calls (OpenCV's only time_t is inline in persistence.hpp, not used).
#  * libgpiod 1.6: the event and *_wait calls take struct timespec, and would be WRONG (the
#    library reads a 32-bit timespec); the project calls none of them (open, find, request,
#    get/set value, release, close). A future event API must go through a file compiled with
#    -U_TIME_BITS -U_FILE_OFFSET_BITS, or poll the line's fd with the project's own timeout.
#  * mbedTLS 2.28: mbedtls_time_t is time_t; it is in mbedtls_ssl_session, mbedtls_ssl_cache and
#    mbedtls_platform_gmtime_r / set_time, none of which the project calls or embeds (its
#    contexts hold only pointers to sessions); tests/arm/abi_test compares the sizes of the
#    structs the project does embed, compiled with and without these flags.
# Changing these flags needs a fresh build directory (CMake keeps CMAKE_CXX_FLAGS in its cache);
# tests/arm's large_file_test fails on a build without them.
set(CMAKE_CXX_FLAGS_INIT "-Wno-psabi -D_FILE_OFFSET_BITS=64 -D_TIME_BITS=64")
set(CMAKE_C_FLAGS_INIT "-D_FILE_OFFSET_BITS=64 -D_TIME_BITS=64")
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch.cmake)
