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
set(CMAKE_CXX_FLAGS_INIT "-Wno-psabi")
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch.cmake)
