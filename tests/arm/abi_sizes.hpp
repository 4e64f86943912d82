#pragma once
// The sizes of the types that cross from the project into a C library: measured in two
// translation units, abi_test.cpp (the project's flags: on 32-bit targets
// -D_FILE_OFFSET_BITS=64 -D_TIME_BITS=64) and abi_sizes_plain.cpp (compiled with both
// undefined, as Debian 12 built its armhf libraries). A struct the project allocates and a
// library fills must have the same size in both.
#include <gpiod.h>
#include <mbedtls/ctr_drbg.h>
#include <mbedtls/entropy.h>
#include <mbedtls/net_sockets.h>
#include <mbedtls/pk.h>
#include <mbedtls/ssl.h>
#include <mbedtls/x509_crt.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>

#include <cstddef>

namespace rgbdmon_test {

struct AbiSizes {
  // Embedded by value in hal/tls/mbedtls_channel.hpp: must not change.
  std::size_t net, ssl, ssl_config, x509_crt, pk, entropy, ctr_drbg;
  // Carry time_t / off_t: change on 32-bit targets, so the project must not hand them to a
  // library (the project calls no function that takes them).
  std::size_t time, off, stat_struct, timespec_struct, ssl_session, gpiod_event;
};

// Internal linkage: each translation unit measures with its own flags.
static inline AbiSizes measure_abi_sizes() {
  return {sizeof(mbedtls_net_context), sizeof(mbedtls_ssl_context), sizeof(mbedtls_ssl_config),
          sizeof(mbedtls_x509_crt),    sizeof(mbedtls_pk_context),  sizeof(mbedtls_entropy_context),
          sizeof(mbedtls_ctr_drbg_context),
          sizeof(time_t), sizeof(off_t), sizeof(struct stat), sizeof(struct timespec),
          sizeof(mbedtls_ssl_session), sizeof(struct gpiod_line_event)};
}

// Measured in abi_sizes_plain.cpp, without the flags.
AbiSizes abi_sizes_plain();

}  // namespace rgbdmon_test
