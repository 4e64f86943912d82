#pragma once
// Directory operations for the per-epoch code, without heap allocation: opendir() mallocs
// its DIR and a 32 kB buffer on every call and std::filesystem builds a path per entry;
// DirReader lists with getdents64 into a buffer reserved when it is constructed (at
// start-up), remove_tree() and make_directories() work with openat/unlinkat/mkdir on the
// stack. Errors are errno values (0 = success) for the caller to put into its own message.
//
//   core::DirReader dir;                         // start-up: reserves the buffer
//   if (int err = dir.open(path)) return ...;    // per epoch: no allocation
//   while (const auto* e = dir.next()) use(e->name, e->directory);
//   if (dir.error()) return ...;
#include <cstddef>
#include <memory>
#include <string_view>

namespace core {

class DirReader {
 public:
  struct Entry {
    std::string_view name;  // valid until the next next() / open() / close()
    bool directory = false;  // symlinks followed, as std::filesystem::is_directory
    bool regular = false;    // a regular file (symlinks followed)
  };

  explicit DirReader(size_t buffer_bytes = 16384);
  ~DirReader();
  DirReader(const DirReader&) = delete;
  DirReader& operator=(const DirReader&) = delete;

  // Opens the directory for listing (closes a previous one); 0 or errno.
  int open(const char* dir);
  void close();
  // The next entry other than "." and "..", nullptr at the end or after an error.
  const Entry* next();
  // errno of the listing that ended next() early, else 0.
  int error() const { return error_; }
  // The open directory's descriptor (for openat/unlinkat/fstatat on its entries), or -1.
  int fd() const { return fd_; }

 private:
  std::unique_ptr<char[]> buf_;
  size_t cap_;
  size_t pos_ = 0, end_ = 0;
  int fd_ = -1;
  int error_ = 0;
  Entry entry_;
};

// Removes path and, for a directory, everything under it (at most 16 levels deep); a path
// that does not exist is success. 0 or the errno of the first failure.
int remove_tree(const char* path);

// mkdir -p: creates path and its missing parents (mode 0750); 0 or errno.
int make_directories(const char* path);

}  // namespace core
