#pragma once
// A broker that cannot be reached: every connect fails (so the uplink defers its records).
// Shared by the cycle, status and fault tests.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "hal/tls/secure_channel.hpp"

namespace rgbdmon_test {

class NoBroker final : public hal::tls::SecureChannel {
 public:
  int connects = 0;
  hal::tls::TlsStatus connect(std::string_view host, uint16_t, int) override {
    ++connects;
    return core::fail(hal::tls::TlsError::Connect, std::string(host) + ": unreachable (test)");
  }
  hal::tls::TlsStatus write(std::span<const uint8_t>) override { return core::fail(hal::tls::TlsError::Connect, "closed"); }
  hal::tls::TlsResult<size_t> read(std::span<uint8_t>, int) override { return core::fail(hal::tls::TlsError::Connect, "closed"); }
  void close() override {}
  bool is_open() const override { return false; }
  uint64_t wire_bytes_sent() const override { return 0; }
  uint64_t wire_bytes_received() const override { return 0; }
};

}  // namespace rgbdmon_test
