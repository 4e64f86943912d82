#include "core/common/directory.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>


namespace core {

namespace {

bool dot_or_dotdot(const char* n) { return n[0] == '.' && (n[1] == '\0' || (n[1] == '.' && n[2] == '\0')); }

int errno_or(int fallback) { return errno ? errno : fallback; }

// Empties the directory open at fd (its entries, recursively) and closes fd.
int empty_directory(int fd, int depth) {
  char buf[4096];
  int err = 0;
  for (;;) {
    const ssize_t n = ::getdents64(fd, buf, sizeof buf);
    if (n <= 0) {
      if (n < 0) err = errno;
      break;
    }
    for (ssize_t off = 0; off < n && err == 0;) {
      const auto* d = reinterpret_cast<const dirent64*>(buf + off);
      off += d->d_reclen;
      if (dot_or_dotdot(d->d_name)) continue;
      if (::unlinkat(fd, d->d_name, 0) == 0 || errno == ENOENT) continue;
      if (errno != EISDIR && errno != EPERM) {
        err = errno;
        break;
      }
      if (depth >= 16) {
        err = ELOOP;
        break;
      }
      const int sub = ::openat(fd, d->d_name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
      if (sub < 0) {
        err = errno;
        break;
      }
      err = empty_directory(sub, depth + 1);
      if (err == 0 && ::unlinkat(fd, d->d_name, AT_REMOVEDIR) != 0 && errno != ENOENT) err = errno;
    }
    if (err) break;
  }
  ::close(fd);
  return err;
}

}  // namespace

DirReader::DirReader(size_t buffer_bytes) : buf_(new char[buffer_bytes]), cap_(buffer_bytes) {}

DirReader::~DirReader() { close(); }

int DirReader::open(const char* dir) {
  close();
  fd_ = ::open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  return fd_ < 0 ? errno_or(EIO) : 0;
}

void DirReader::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  pos_ = end_ = 0;
  error_ = 0;
}

const DirReader::Entry* DirReader::next() {
  if (fd_ < 0) return nullptr;
  for (;;) {
    if (pos_ >= end_) {
      const ssize_t n = ::getdents64(fd_, buf_.get(), cap_);
      if (n <= 0) {
        if (n < 0) error_ = errno_or(EIO);
        return nullptr;
      }
      pos_ = 0;
      end_ = size_t(n);
    }
    const auto* d = reinterpret_cast<const dirent64*>(buf_.get() + pos_);
    pos_ += d->d_reclen;
    if (dot_or_dotdot(d->d_name)) continue;
    entry_.name = d->d_name;
    unsigned char type = d->d_type;
    if (type == DT_UNKNOWN || type == DT_LNK) {
      struct stat st {};
      type = ::fstatat(fd_, d->d_name, &st, 0) != 0 ? DT_UNKNOWN
             : S_ISDIR(st.st_mode)                  ? DT_DIR
             : S_ISREG(st.st_mode)                  ? DT_REG
                                                    : DT_UNKNOWN;
    }
    entry_.directory = type == DT_DIR;
    entry_.regular = type == DT_REG;
    return &entry_;
  }
}

int remove_tree(const char* path) {
  if (::unlinkat(AT_FDCWD, path, 0) == 0 || errno == ENOENT) return 0;
  if (errno != EISDIR && errno != EPERM) return errno;
  const int fd = ::open(path, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return errno == ENOENT ? 0 : errno_or(EIO);
  if (const int err = empty_directory(fd, 1)) return err;
  return ::rmdir(path) == 0 || errno == ENOENT ? 0 : errno_or(EIO);
}

int make_directories(const char* path) {
  char s[PATH_MAX];
  const size_t len = std::strlen(path);
  if (len >= sizeof s) return ENAMETOOLONG;
  std::memcpy(s, path, len + 1);
  // Each prefix ending before a '/', then the whole path.
  for (size_t i = 1; i <= len; ++i) {
    if (s[i] != '/' && s[i] != '\0') continue;
    const char keep = s[i];
    s[i] = '\0';
    const int r = ::mkdir(s, 0750);
    const int err = r == 0 ? 0 : errno;
    s[i] = keep;
    if (err == 0 || err == EEXIST) continue;
    return err;
  }
  struct stat st {};
  if (::stat(path, &st) != 0) return errno_or(EIO);
  return S_ISDIR(st.st_mode) ? 0 : ENOTDIR;
}

}  // namespace core
