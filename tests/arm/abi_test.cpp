// On every target the project has 64-bit time_t and off_t; the library structs it embeds
// have the same size with and without the flags that give them (toolchains/arm-linux-gnueabihf.cmake).
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/arm/abi_sizes.hpp"

namespace {

using rgbdmon_test::AbiSizes;

TEST(Abi, TimeAndFileOffsetsAre64Bit) {
  const char* how = "a 32-bit target needs -D_FILE_OFFSET_BITS=64 -D_TIME_BITS=64 (its toolchain file; a fresh build dir)";
  EXPECT_EQ(sizeof(time_t), 8u) << how;
  EXPECT_EQ(sizeof(off_t), 8u) << how;
  EXPECT_EQ(sizeof(timespec::tv_sec), 8u);
  EXPECT_EQ(sizeof(static_cast<struct stat*>(nullptr)->st_size), 8u);
}

TEST(Abi, EmbeddedMbedtlsContextsHaveTheLibrarysSize) {
  const AbiSizes p = rgbdmon_test::measure_abi_sizes(), lib = rgbdmon_test::abi_sizes_plain();
  EXPECT_EQ(p.net, lib.net);
  EXPECT_EQ(p.ssl, lib.ssl);
  EXPECT_EQ(p.ssl_config, lib.ssl_config);
  EXPECT_EQ(p.x509_crt, lib.x509_crt);
  EXPECT_EQ(p.pk, lib.pk);
  EXPECT_EQ(p.entropy, lib.entropy);
  EXPECT_EQ(p.ctr_drbg, lib.ctr_drbg);
}

// The control: the flags really differ between the two units on a 32-bit target (so the
// test above compares two different views), and types carrying a time do change there.
TEST(Abi, TimeCarryingTypesDifferOnlyOn32BitTargets) {
  const AbiSizes p = rgbdmon_test::measure_abi_sizes(), lib = rgbdmon_test::abi_sizes_plain();
  std::printf("sizes project/library: time_t %zu/%zu off_t %zu/%zu stat %zu/%zu timespec %zu/%zu "
              "mbedtls_ssl_session %zu/%zu gpiod_line_event %zu/%zu\n",
              p.time, lib.time, p.off, lib.off, p.stat_struct, lib.stat_struct, p.timespec_struct,
              lib.timespec_struct, p.ssl_session, lib.ssl_session, p.gpiod_event, lib.gpiod_event);
  if (sizeof(void*) == 4) {
    EXPECT_EQ(lib.time, 4u);
    EXPECT_EQ(lib.off, 4u);
    EXPECT_NE(p.stat_struct, lib.stat_struct);
    EXPECT_NE(p.timespec_struct, lib.timespec_struct);
    EXPECT_NE(p.ssl_session, lib.ssl_session);
    EXPECT_NE(p.gpiod_event, lib.gpiod_event);
  } else {
    EXPECT_EQ(p.time, lib.time);
    EXPECT_EQ(p.stat_struct, lib.stat_struct);
    EXPECT_EQ(p.ssl_session, lib.ssl_session);
    EXPECT_EQ(p.gpiod_event, lib.gpiod_event);
  }
}

}  // namespace
