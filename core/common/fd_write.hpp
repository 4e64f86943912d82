#pragma once
// write_all: writes every byte to a file descriptor, going on after short writes and
// EINTR; false on any other error (errno says which) or a write of 0 bytes. For the plain
// files, sockets and terminals of the appliance (no heap, no FILE).
#include <unistd.h>

#include <cerrno>
#include <cstddef>

namespace core {

inline bool write_all(int fd, const void* data, size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w, n -= size_t(w);
  }
  return true;
}

}  // namespace core
