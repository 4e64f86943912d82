#include "firmware/storage/atomic_file.hpp"

#include <fcntl.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/common/fd_write.hpp"
#include "core/common/strings.hpp"

namespace firmware::storage {

namespace {

using core::strprintf;

StorageStatus io_error(const char* what, const char* path) {
  return core::fail(StorageError::Io, strprintf("%s %s: %s", what, path, std::strerror(errno)));
}

// The directory part of `file` ("." when there is none) into dir.
void dir_of(const char* file, char (&dir)[PATH_MAX]) {
  const char* slash = std::strrchr(file, '/');
  if (!slash) std::snprintf(dir, sizeof dir, ".");
  else if (slash == file) std::snprintf(dir, sizeof dir, "/");
  else std::snprintf(dir, sizeof dir, "%.*s", int(slash - file), file);
}

// Opens the temporary, lets `fill` write into it, then syncs and renames it into place.
template <class Fill>
StorageStatus write_via_temp(const char* file, mode_t mode, Fill fill) {
  char dir[PATH_MAX], tmp[PATH_MAX];
  dir_of(file, dir);
  const char* slash = std::strrchr(file, '/');
  const char* base = slash ? slash + 1 : file;
  if (std::snprintf(tmp, sizeof tmp, "%s/.%s.tmp", dir, base) >= int(sizeof tmp)) {
    errno = ENAMETOOLONG;
    return io_error("cannot create a temporary for", file);
  }
  const int fd = ::open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  if (fd < 0) return io_error("cannot create", tmp);
  StorageStatus st;
  if (::fchmod(fd, mode) != 0) st = io_error("cannot chmod", tmp);  // an old temporary may have had other bits
  if (st) st = fill(fd, tmp);
  if (st && ::fsync(fd) != 0) st = io_error("cannot fsync", tmp);
  if (::close(fd) != 0 && st) st = io_error("cannot close", tmp);
  if (st && ::rename(tmp, file) != 0) st = io_error("cannot rename into place", file);
  if (!st) {
    ::unlink(tmp);
    return st;
  }
  return fsync_dir(dir);
}

}  // namespace

bool is_temp_name(std::string_view n) {
  return n.size() > 5 && n.front() == '.' && n.substr(n.size() - 4) == ".tmp";
}

StorageStatus fsync_dir(const char* dir) {
  const int fd = ::open(*dir ? dir : ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return io_error("cannot open directory", dir);
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) return io_error("cannot fsync directory", dir);
  return {};
}

StorageStatus write_file_atomic(const char* file, std::string_view bytes, mode_t mode) {
  return write_via_temp(file, mode, [&](int fd, const char* tmp) -> StorageStatus {
    if (!core::write_all(fd, bytes.data(), bytes.size())) return io_error("cannot write", tmp);
    return {};
  });
}

StorageStatus copy_file_atomic(const char* src, const char* dst) {
  const int in = ::open(src, O_RDONLY | O_CLOEXEC);
  if (in < 0) return io_error("cannot open", src);
  StorageStatus st = write_via_temp(dst, 0640, [&](int fd, const char* tmp) -> StorageStatus {
    char buf[65536];
    while (true) {
      const ssize_t r = ::read(in, buf, sizeof buf);
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) return io_error("cannot read", src);
      if (r == 0) return {};
      if (!core::write_all(fd, buf, size_t(r))) return io_error("cannot write", tmp);
    }
  });
  ::close(in);
  return st;
}

}  // namespace firmware::storage
