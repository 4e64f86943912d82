#pragma once
// MbedtlsChannel: SecureChannel on mbedTLS 2.28. TLS 1.2 or later only; the server
// certificate must chain to the configured CA and match the expected host name; the device
// presents its own certificate and key (mutual TLS). configure() refuses a private key
// file readable by group or others or owned by another user. Errors name host:port (or the file) and the mbedTLS
// reason; key material is never logged. Contexts are set up once in configure(); connect()
// reuses them (session reset), so reconnecting does not rebuild the configuration.
#include <string>

#include <mbedtls/ctr_drbg.h>
#include <mbedtls/entropy.h>
#include <mbedtls/net_sockets.h>
#include <mbedtls/pk.h>
#include <mbedtls/ssl.h>
#include <mbedtls/x509_crt.h>

#include "hal/tls/secure_channel.hpp"

namespace hal::tls {

struct TlsConfig {
  std::string ca_file;      // PEM: the CA that signed the broker's certificate
  std::string cert_file;    // PEM: the device certificate
  std::string key_file;     // PEM: the device key, mode 0600 or stricter
  std::string server_name;  // expected name in the server certificate; empty = the host
};

class MbedtlsChannel final : public SecureChannel {
 public:
  MbedtlsChannel();
  ~MbedtlsChannel() override;
  MbedtlsChannel(const MbedtlsChannel&) = delete;
  MbedtlsChannel& operator=(const MbedtlsChannel&) = delete;

  TlsStatus configure(const TlsConfig& config);

  TlsStatus connect(std::string_view host, uint16_t port, int timeout_ms) override;
  TlsStatus write(std::span<const uint8_t> data) override;
  TlsResult<size_t> read(std::span<uint8_t> buf, int timeout_ms) override;
  void close() override;
  bool is_open() const override { return open_; }
  uint64_t wire_bytes_sent() const override { return sent_; }
  uint64_t wire_bytes_received() const override { return received_; }

 private:
  static int send_cb(void* self, const unsigned char* buf, size_t len);
  static int recv_timeout_cb(void* self, unsigned char* buf, size_t len, uint32_t timeout_ms);
  TlsStatus tcp_connect(int timeout_ms);
  core::Error<TlsError> io_error(TlsError code, const char* what, int rc) const;

  mbedtls_net_context net_;
  mbedtls_ssl_context ssl_;
  mbedtls_ssl_config conf_;
  mbedtls_x509_crt ca_, cert_;
  mbedtls_pk_context key_;
  mbedtls_entropy_context entropy_;
  mbedtls_ctr_drbg_context drbg_;
  bool configured_ = false, open_ = false;
  std::string server_name_;
  std::string peer_;  // "host:port" for messages
  std::string host_;
  uint16_t port_ = 0;
  uint64_t sent_ = 0, received_ = 0;
};

}  // namespace hal::tls
