#include "hal/tls/mbedtls_channel.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <mbedtls/error.h>

#include "core/common/strings.hpp"

namespace hal::tls {
namespace {

std::string mbed_reason(int rc) {
  char buf[160];
  mbedtls_strerror(rc, buf, sizeof buf);
  return core::strprintf("%s (-0x%04x)", buf, static_cast<unsigned>(-rc));
}

TlsStatus check_key_mode(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return core::fail(TlsError::Config, core::strprintf("tls: key file %s: %s", path.c_str(), std::strerror(errno)));
  if (st.st_mode & (S_IRWXG | S_IRWXO))
    return core::fail(TlsError::KeyPermissions,
                      core::strprintf("tls: key file %s is accessible by group/others (mode %04o); refusing it, "
                                      "make it 0600",
                                      path.c_str(), static_cast<unsigned>(st.st_mode & 07777)));
  if (st.st_uid != ::geteuid())
    return core::fail(TlsError::KeyPermissions,
                      core::strprintf("tls: key file %s is owned by uid %u, not by this user (uid %u); refusing it",
                                      path.c_str(), static_cast<unsigned>(st.st_uid), static_cast<unsigned>(::geteuid())));
  return {};
}

}  // namespace

MbedtlsChannel::MbedtlsChannel() {
  mbedtls_net_init(&net_);
  mbedtls_ssl_init(&ssl_);
  mbedtls_ssl_config_init(&conf_);
  mbedtls_x509_crt_init(&ca_);
  mbedtls_x509_crt_init(&cert_);
  mbedtls_pk_init(&key_);
  mbedtls_entropy_init(&entropy_);
  mbedtls_ctr_drbg_init(&drbg_);
}

MbedtlsChannel::~MbedtlsChannel() {
  close();
  mbedtls_ssl_free(&ssl_);
  mbedtls_ssl_config_free(&conf_);
  mbedtls_x509_crt_free(&ca_);
  mbedtls_x509_crt_free(&cert_);
  mbedtls_pk_free(&key_);
  mbedtls_ctr_drbg_free(&drbg_);
  mbedtls_entropy_free(&entropy_);
}

TlsStatus MbedtlsChannel::configure(const TlsConfig& c) {
  if (configured_) return core::fail(TlsError::Config, "tls: channel already configured");
  if (auto st = check_key_mode(c.key_file); !st) return st;
  auto file_error = [](const char* what, const std::string& path, int rc) {
    return core::fail(TlsError::Config,
                      core::strprintf("tls: %s %s: %s", what, path.c_str(), mbed_reason(rc).c_str()));
  };
  int rc;
  if ((rc = mbedtls_x509_crt_parse_file(&ca_, c.ca_file.c_str())) != 0) return file_error("CA file", c.ca_file, rc);
  if ((rc = mbedtls_x509_crt_parse_file(&cert_, c.cert_file.c_str())) != 0)
    return file_error("certificate file", c.cert_file, rc);
  if ((rc = mbedtls_pk_parse_keyfile(&key_, c.key_file.c_str(), nullptr)) != 0)
    return file_error("key file", c.key_file, rc);
  static constexpr unsigned char kPers[] = "rgbdmon-uplink";
  if ((rc = mbedtls_ctr_drbg_seed(&drbg_, mbedtls_entropy_func, &entropy_, kPers, sizeof kPers - 1)) != 0)
    return core::fail(TlsError::Config, "tls: random generator: " + mbed_reason(rc));
  if ((rc = mbedtls_ssl_config_defaults(&conf_, MBEDTLS_SSL_IS_CLIENT, MBEDTLS_SSL_TRANSPORT_STREAM,
                                        MBEDTLS_SSL_PRESET_DEFAULT)) != 0)
    return core::fail(TlsError::Config, "tls: config defaults: " + mbed_reason(rc));
  mbedtls_ssl_conf_min_version(&conf_, MBEDTLS_SSL_MAJOR_VERSION_3, MBEDTLS_SSL_MINOR_VERSION_3);  // TLS 1.2
  mbedtls_ssl_conf_authmode(&conf_, MBEDTLS_SSL_VERIFY_REQUIRED);
  mbedtls_ssl_conf_ca_chain(&conf_, &ca_, nullptr);
  mbedtls_ssl_conf_rng(&conf_, mbedtls_ctr_drbg_random, &drbg_);
  if ((rc = mbedtls_ssl_conf_own_cert(&conf_, &cert_, &key_)) != 0)
    return file_error("certificate/key pair", c.cert_file, rc);
  if ((rc = mbedtls_ssl_setup(&ssl_, &conf_)) != 0) return core::fail(TlsError::Config, "tls: setup: " + mbed_reason(rc));
  server_name_ = c.server_name;
  configured_ = true;
  return {};
}

// Own send instead of mbedtls_net_send: MSG_NOSIGNAL, so a peer that went away is an error
// (not SIGPIPE), and the socket's send timeout (EAGAIN on a blocking socket) is a failure.
int MbedtlsChannel::send_cb(void* self, const unsigned char* buf, size_t len) {
  auto* c = static_cast<MbedtlsChannel*>(self);
  for (;;) {
    const ssize_t r = ::send(c->net_.fd, buf, len, MSG_NOSIGNAL);
    if (r >= 0) {
      c->sent_ += static_cast<uint64_t>(r);
      return static_cast<int>(r);
    }
    if (errno == EINTR) continue;
    return errno == EPIPE || errno == ECONNRESET ? MBEDTLS_ERR_NET_CONN_RESET : MBEDTLS_ERR_NET_SEND_FAILED;
  }
}

int MbedtlsChannel::recv_timeout_cb(void* self, unsigned char* buf, size_t len, uint32_t timeout_ms) {
  auto* c = static_cast<MbedtlsChannel*>(self);
  const int r = mbedtls_net_recv_timeout(&c->net_, buf, len, timeout_ms);
  if (r > 0) c->received_ += static_cast<uint64_t>(r);
  return r;
}

core::Error<TlsError> MbedtlsChannel::io_error(TlsError code, const char* what, int rc) const {
  return core::fail(code, core::strprintf("tls: %s: %s: %s", peer_.c_str(), what, mbed_reason(rc).c_str()));
}

TlsStatus MbedtlsChannel::tcp_connect(int timeout_ms) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* list = nullptr;
  const std::string port = std::to_string(port_);
  if (const int g = ::getaddrinfo(host_.c_str(), port.c_str(), &hints, &list); g != 0)
    return core::fail(TlsError::Resolve, core::strprintf("tls: %s: cannot resolve: %s", peer_.c_str(), gai_strerror(g)));
  int last_errno = ETIMEDOUT;
  for (addrinfo* a = list; a; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol);
    if (fd < 0) {
      last_errno = errno;
      continue;
    }
    int rc = ::connect(fd, a->ai_addr, a->ai_addrlen);
    if (rc != 0 && errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      rc = ::poll(&p, 1, timeout_ms);
      int err = ETIMEDOUT;
      socklen_t len = sizeof err;
      if (rc == 1) ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
      rc = err ? -1 : 0;
      errno = err;
    }
    if (rc == 0) {
      ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
      timeval tv{timeout_ms / 1000, (timeout_ms % 1000) * 1000};
      ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);  // bounded writes
      net_.fd = fd;
      ::freeaddrinfo(list);
      return {};
    }
    last_errno = errno;
    ::close(fd);
  }
  ::freeaddrinfo(list);
  return core::fail(TlsError::Connect, core::strprintf("tls: %s: connect: %s", peer_.c_str(), std::strerror(last_errno)));
}

TlsStatus MbedtlsChannel::connect(std::string_view host, uint16_t port, int timeout_ms) {
  if (!configured_) return core::fail(TlsError::Config, "tls: connect before configure");
  close();
  host_.assign(host);
  port_ = port;
  peer_ = core::strprintf("%s:%u", host_.c_str(), static_cast<unsigned>(port));
  if (auto st = tcp_connect(timeout_ms); !st) return st;
  open_ = true;  // from here close() cleans up
  int rc = mbedtls_ssl_session_reset(&ssl_);
  if (rc == 0) rc = mbedtls_ssl_set_hostname(&ssl_, server_name_.empty() ? host_.c_str() : server_name_.c_str());
  if (rc != 0) {
    close();
    return io_error(TlsError::Handshake, "session setup", rc);
  }
  mbedtls_ssl_set_bio(&ssl_, this, send_cb, nullptr, recv_timeout_cb);
  mbedtls_ssl_conf_read_timeout(&conf_, static_cast<uint32_t>(timeout_ms));
  while ((rc = mbedtls_ssl_handshake(&ssl_)) != 0) {
    if (rc == MBEDTLS_ERR_SSL_WANT_READ || rc == MBEDTLS_ERR_SSL_WANT_WRITE) continue;
    const uint32_t flags = mbedtls_ssl_get_verify_result(&ssl_);
    close();
    if (rc == MBEDTLS_ERR_X509_CERT_VERIFY_FAILED && flags != 0 && flags != uint32_t(-1)) {
      char info[512];
      mbedtls_x509_crt_verify_info(info, sizeof info, "", flags);
      for (char* p = info; *p; ++p)
        if (*p == '\n') *p = (p[1] ? ';' : '\0');
      return core::fail(TlsError::Verify,
                        core::strprintf("tls: %s: server certificate rejected (expected name '%s'): %s", peer_.c_str(),
                                        server_name_.empty() ? host_.c_str() : server_name_.c_str(), info));
    }
    const char* hint = (rc == MBEDTLS_ERR_SSL_CONN_EOF || rc == MBEDTLS_ERR_NET_CONN_RESET ||
                        rc == MBEDTLS_ERR_SSL_INVALID_RECORD || rc == MBEDTLS_ERR_SSL_BAD_HS_PROTOCOL_VERSION ||
                        rc == MBEDTLS_ERR_SSL_TIMEOUT)
                           ? "TLS handshake failed (is the server speaking TLS on this port?)"
                           : "TLS handshake failed";
    return io_error(TlsError::Handshake, hint, rc);
  }
  return {};
}

TlsStatus MbedtlsChannel::write(std::span<const uint8_t> data) {
  if (!open_) return core::fail(TlsError::Closed, "tls: write on a closed channel");
  size_t done = 0;
  while (done < data.size()) {
    const int rc = mbedtls_ssl_write(&ssl_, data.data() + done, data.size() - done);
    if (rc == MBEDTLS_ERR_SSL_WANT_READ || rc == MBEDTLS_ERR_SSL_WANT_WRITE) continue;
    if (rc < 0) {
      auto e = io_error(TlsError::Io, "write", rc);
      close();
      return e;
    }
    done += static_cast<size_t>(rc);
  }
  return {};
}

TlsResult<size_t> MbedtlsChannel::read(std::span<uint8_t> buf, int timeout_ms) {
  if (!open_) return core::fail(TlsError::Closed, "tls: read on a closed channel");
  mbedtls_ssl_conf_read_timeout(&conf_, static_cast<uint32_t>(timeout_ms > 0 ? timeout_ms : 1));
  for (;;) {
    const int rc = mbedtls_ssl_read(&ssl_, buf.data(), buf.size());
    if (rc > 0) return static_cast<size_t>(rc);
    if (rc == MBEDTLS_ERR_SSL_WANT_READ || rc == MBEDTLS_ERR_SSL_WANT_WRITE) continue;
    if (rc == MBEDTLS_ERR_SSL_TIMEOUT) return size_t{0};
    auto e = rc == 0 || rc == MBEDTLS_ERR_SSL_PEER_CLOSE_NOTIFY
                 ? core::fail(TlsError::Closed, core::strprintf("tls: %s: connection closed by the peer", peer_.c_str()))
                 : io_error(TlsError::Io, "read", rc);
    close();
    return e;
  }
}

void MbedtlsChannel::close() {
  if (!open_) return;
  mbedtls_ssl_close_notify(&ssl_);
  mbedtls_net_free(&net_);
  open_ = false;
}

}  // namespace hal::tls
