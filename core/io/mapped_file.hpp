#pragma once
// A read-only memory map of a whole file (POSIX mmap): the readers parse straight from the
// page cache, with no heap buffer and no copy. An empty file maps to an empty view.
#include <filesystem>
#include <string_view>

#include "core/io/io_error.hpp"

namespace core::io {

class MappedFile {
 public:
  MappedFile() = default;
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  // NotFound when the file does not exist, Unreadable when it cannot be opened or mapped
  // (or is a directory). Replaces a previous mapping.
  IoStatus open(const std::filesystem::path& file);
  IoStatus open(const char* file);
  void close();

  std::string_view text() const { return {data_, size_}; }
  const unsigned char* bytes() const { return reinterpret_cast<const unsigned char*>(data_); }
  size_t size() const { return size_; }

 private:
  const char* data_ = nullptr;
  size_t size_ = 0;
};

}  // namespace core::io
