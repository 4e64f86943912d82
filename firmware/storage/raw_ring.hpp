#pragma once
// The ring of raw files (images, scans) on disk: <dir>/<epoch id, 12 digits>/<name>.
// Every file is written atomically (atomic_file.hpp), so a listed file is always complete.
// A size quota holds: before a file is written the oldest epochs are evicted until it
// fits, never the protected (reference) epoch and never the epoch being written. open()
// removes temporaries left by a crash and counts what is there. The per-epoch bookkeeping
// lives in a vector reserved in open() (max_epochs), paths are built on the stack and
// directories are listed with a core::DirReader whose buffer comes with the ring, so store(),
// store_file(), store_dir() and the eviction they cause make no heap allocation of their own.
#include <limits.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/bounded_vector.hpp"
#include "core/common/deadline.hpp"
#include "core/common/directory.hpp"
#include "firmware/storage/storage_error.hpp"

namespace firmware::storage {

class RawRing {
 public:
  StorageStatus open(const std::filesystem::path& dir, std::uint64_t quota_bytes, size_t max_epochs);

  // The reference epoch: never evicted (0 = none).
  void protect(std::int64_t epoch) { protected_ = epoch; }
  std::int64_t protected_epoch() const { return protected_; }

  StorageStatus store(std::int64_t epoch, std::string_view name, std::string_view bytes);
  StorageStatus store_file(std::int64_t epoch, std::string_view name, const char* src);
  StorageStatus store_file(std::int64_t epoch, std::string_view name, const std::filesystem::path& src) {
    return store_file(epoch, name, src.c_str());
  }
  // Every regular file of the directory src (e.g. an epoch's bundle), under its own name.
  // Once the deadline has passed it stops before the next file (StorageError::TimeLimit);
  // the files stored so far stay (complete) for the caller to remove().
  StorageStatus store_dir(std::int64_t epoch, const char* src, const core::Deadline& deadline = {});

  // Complete files of an epoch (temporaries are never listed), sorted by name.
  StorageStatus files(std::int64_t epoch, std::vector<std::string>& out) const;
  bool has(std::int64_t epoch) const;
  std::int64_t newest() const { return epochs_.empty() ? 0 : epochs_.back().epoch; }  // 0 = none
  // Removes an epoch's files (e.g. of an epoch whose commit a power cut prevented).
  StorageStatus remove(std::int64_t epoch);
  std::filesystem::path epoch_dir(std::int64_t epoch) const;

  std::uint64_t used_bytes() const { return used_; }
  std::uint64_t quota_bytes() const { return quota_; }
  size_t epoch_count() const { return epochs_.size(); }
  size_t temporaries_removed() const { return cleaned_; }

 private:
  struct Usage {
    std::int64_t epoch;
    std::uint64_t bytes;
  };
  using PathBuf = char[PATH_MAX];
  // <dir>/<epoch> or, with a name, <dir>/<epoch>/<name>.
  const char* path_of(std::int64_t epoch, std::string_view name, PathBuf& buf) const;
  StorageStatus make_room(std::int64_t epoch, std::string_view name, std::uint64_t bytes, std::uint64_t replaced);
  StorageStatus evict(size_t index);
  StorageStatus begin(std::int64_t epoch, std::string_view name, std::uint64_t bytes, PathBuf& target);
  void account(std::int64_t epoch, std::uint64_t bytes);
  static bool valid_name(std::string_view name);

  std::filesystem::path dir_;
  std::string dir_text_;  // dir_ as text, for the paths built on the stack
  std::uint64_t quota_ = 0, used_ = 0;
  std::int64_t protected_ = 0;
  size_t cleaned_ = 0;
  core::BoundedVector<Usage> epochs_;  // sorted by epoch id
  core::DirReader listing_;            // store_dir()'s
};

}  // namespace firmware::storage
