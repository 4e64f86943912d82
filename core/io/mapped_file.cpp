#include "core/io/mapped_file.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <limits>

#include "core/common/strings.hpp"

namespace core::io {

MappedFile::~MappedFile() { close(); }

void MappedFile::close() {
  if (data_ && size_ > 0) ::munmap(const_cast<char*>(data_), size_);
  data_ = nullptr;
  size_ = 0;
}

IoStatus MappedFile::open(const std::filesystem::path& file) { return open(file.c_str()); }

IoStatus MappedFile::open(const char* file) {
  close();
  const int fd = ::open(file, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    return fail(err == ENOENT ? IoError::NotFound : IoError::Unreadable,
                strprintf("%s: cannot open: %s", file, std::strerror(err)));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {  // EOVERFLOW: > 2 GiB with a 32-bit off_t (armhf)
    const int err = errno;
    ::close(fd);
    return fail(IoError::Unreadable, strprintf("%s: cannot stat: %s", file, std::strerror(err)));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return fail(IoError::Unreadable, strprintf("%s: not a regular file", file));
  }
  // 64-bit off_t, 32-bit size_t (armhf with large-file support): fail rather than map a
  // truncated length.
  if constexpr (sizeof(st.st_size) > sizeof(size_t)) {
    if (st.st_size > static_cast<decltype(st.st_size)>(std::numeric_limits<size_t>::max())) {
      ::close(fd);
      return fail(IoError::Unreadable,
                  strprintf("%s: %jd bytes do not fit this target's address space", file,
                            static_cast<std::intmax_t>(st.st_size)));
    }
  }
  if (st.st_size > 0) {
    int flags = MAP_PRIVATE;
#ifdef MAP_POPULATE
    flags |= MAP_POPULATE;  // the readers touch every page: fault them in at once
#endif
    void* p = ::mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ, flags, fd, 0);
    if (p == MAP_FAILED) {
      const int err = errno;
      ::close(fd);
      return fail(IoError::Unreadable,
                  strprintf("%s: cannot map: %s", file, std::strerror(err)));
    }
    data_ = static_cast<const char*>(p);
    size_ = static_cast<size_t>(st.st_size);
  }
  ::close(fd);
  return {};
}

}  // namespace core::io
