#include "firmware/storage/raw_ring.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/common/strings.hpp"
#include "firmware/storage/atomic_file.hpp"

namespace firmware::storage {

namespace fs = std::filesystem;
using core::fail;
using core::strprintf;

namespace {

// "000000000123" -> 123, or 0 when the name is not an epoch directory.
std::int64_t epoch_of(const std::string& name) {
  if (name.size() != 12 || !std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return 0;
  return std::strtoll(name.c_str(), nullptr, 10);
}

}  // namespace

bool RawRing::valid_name(std::string_view n) {
  if (n.empty() || n.size() > 64 || n.front() == '.') return false;
  return std::all_of(n.begin(), n.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
           c == '-';
  });
}

fs::path RawRing::epoch_dir(std::int64_t epoch) const {
  return dir_ / strprintf("%012lld", (long long)epoch);
}

StorageStatus RawRing::open(const fs::path& dir, std::uint64_t quota_bytes, size_t max_epochs) {
  dir_ = dir;
  dir_text_ = dir.string();
  quota_ = quota_bytes;
  used_ = 0;
  cleaned_ = 0;
  epochs_.reserve(max_epochs);
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) return fail(StorageError::Open, strprintf("raw ring %s: cannot create: %s", dir_.c_str(), ec.message().c_str()));
  for (const auto& top : fs::directory_iterator(dir_, ec)) {
    const std::string name = top.path().filename().string();
    const std::int64_t id = top.is_directory() ? epoch_of(name) : 0;
    if (id == 0) {
      if (is_temp_name(name) && fs::remove_all(top.path(), ec) > 0) ++cleaned_;  // a file, or an evicted epoch
      continue;
    }
    std::uint64_t bytes = 0;
    bool any = false;
    for (const auto& f : fs::directory_iterator(top.path(), ec)) {
      if (is_temp_name(f.path().filename().string())) {
        if (fs::remove(f.path(), ec)) ++cleaned_;
      } else if (f.is_regular_file()) {
        bytes += f.file_size();
        any = true;
      }
    }
    if (!any) {
      fs::remove(top.path(), ec);
      continue;
    }
    if (!epochs_.try_push(Usage{id, bytes}))
      return fail(StorageError::Capacity, strprintf("raw ring %s: more than %zu epochs on disk (capacity)",
                                                    dir_.c_str(), epochs_.capacity()));
    used_ += bytes;
  }
  if (ec) return fail(StorageError::Open, strprintf("raw ring %s: cannot list: %s", dir_.c_str(), ec.message().c_str()));
  std::sort(epochs_.begin(), epochs_.end(), [](const Usage& a, const Usage& b) { return a.epoch < b.epoch; });
  if (cleaned_ > 0) return fsync_dir(dir_text_.c_str());
  return {};
}

bool RawRing::has(std::int64_t epoch) const {
  return std::any_of(epochs_.begin(), epochs_.end(), [&](const Usage& u) { return u.epoch == epoch; });
}

const char* RawRing::path_of(std::int64_t epoch, std::string_view name, PathBuf& buf) const {
  if (name.empty()) std::snprintf(buf, sizeof buf, "%s/%012lld", dir_text_.c_str(), (long long)epoch);
  else std::snprintf(buf, sizeof buf, "%s/%012lld/%.*s", dir_text_.c_str(), (long long)epoch, int(name.size()), name.data());
  return buf;
}

StorageStatus RawRing::evict(size_t i) {
  // The epoch's directory is first renamed to a temporary name (atomic): a power cut while
  // its files are removed leaves a temporary, which open() removes, never an epoch directory
  // with some of its files gone that would be taken for a complete one.
  PathBuf live, d;
  path_of(epochs_[i].epoch, {}, live);
  std::snprintf(d, sizeof d, "%s/.%012lld.evict.tmp", dir_text_.c_str(), (long long)epochs_[i].epoch);
  if (::rename(live, d) != 0) {
    if (errno != ENOENT)
      return fail(StorageError::Io, strprintf("raw ring: cannot remove %s: %s", live, std::strerror(errno)));
  } else if (auto st = fsync_dir(dir_text_.c_str()); !st) {
    return st;
  }
  if (const int err = core::remove_tree(d))
    return fail(StorageError::Io, strprintf("raw ring: cannot remove %s: %s", d, std::strerror(err)));
  used_ -= epochs_[i].bytes;
  const std::int64_t gone = epochs_[i].epoch;
  epochs_.retain([&](const Usage& u) { return u.epoch != gone; });
  return fsync_dir(dir_text_.c_str());
}

StorageStatus RawRing::remove(std::int64_t epoch) {
  for (size_t i = 0; i < epochs_.size(); ++i)
    if (epochs_[i].epoch == epoch) return evict(i);
  return {};
}

StorageStatus RawRing::make_room(std::int64_t epoch, std::string_view name, std::uint64_t bytes,
                                 std::uint64_t replaced) {
  if (bytes > quota_)
    return fail(StorageError::Quota, strprintf("raw ring: %.*s of epoch %lld (%llu bytes) is larger than the quota (%llu bytes)",
                                               int(name.size()), name.data(), (long long)epoch,
                                               (unsigned long long)bytes, (unsigned long long)quota_));
  const bool new_epoch = !has(epoch);
  while (used_ - replaced + bytes > quota_ || (new_epoch && epochs_.full())) {
    size_t victim = epochs_.size();
    for (size_t i = 0; i < epochs_.size() && victim == epochs_.size(); ++i)
      if (epochs_[i].epoch != protected_ && epochs_[i].epoch != epoch) victim = i;
    if (victim == epochs_.size())
      return fail(used_ - replaced + bytes > quota_ ? StorageError::Quota : StorageError::Capacity,
                  strprintf("raw ring: no room for %.*s of epoch %lld: only the reference and the current epoch are "
                            "left (%llu of %llu bytes used)",
                            int(name.size()), name.data(), (long long)epoch, (unsigned long long)used_,
                            (unsigned long long)quota_));
    if (auto st = evict(victim); !st) return st;
  }
  return {};
}

void RawRing::account(std::int64_t epoch, std::uint64_t bytes) {
  used_ += bytes;
  for (auto& u : epochs_)
    if (u.epoch == epoch) {
      u.bytes += bytes;
      return;
    }
  const bool pushed = epochs_.try_push(Usage{epoch, bytes});  // room was made in make_room()
  (void)pushed;
  std::sort(epochs_.begin(), epochs_.end(), [](const Usage& a, const Usage& b) { return a.epoch < b.epoch; });
}

StorageStatus RawRing::begin(std::int64_t epoch, std::string_view name, std::uint64_t bytes, PathBuf& target) {
  if (epoch <= 0 || !valid_name(name))
    return fail(StorageError::Refused, strprintf("raw ring: bad file name '%.*s' or epoch %lld", int(name.size()),
                                                 name.data(), (long long)epoch));
  path_of(epoch, name, target);
  struct stat old{};
  const std::uint64_t replaced = ::stat(target, &old) == 0 ? std::uint64_t(old.st_size) : 0;
  if (auto st = make_room(epoch, name, bytes, replaced); !st) return st;
  PathBuf d;
  if (::mkdir(path_of(epoch, {}, d), 0750) == 0) {
    if (auto st = fsync_dir(dir_text_.c_str()); !st) return st;
  } else if (errno != EEXIST) {
    return fail(StorageError::Io, strprintf("raw ring: cannot create %s: %s", d, std::strerror(errno)));
  }
  // A file being replaced no longer counts.
  for (auto& u : epochs_)
    if (u.epoch == epoch) u.bytes -= replaced, used_ -= replaced;
  return {};
}

StorageStatus RawRing::store(std::int64_t epoch, std::string_view name, std::string_view bytes) {
  PathBuf target;
  if (auto st = begin(epoch, name, bytes.size(), target); !st) return st;
  if (auto st = write_file_atomic(target, bytes); !st) return st;
  account(epoch, bytes.size());
  return {};
}

StorageStatus RawRing::store_file(std::int64_t epoch, std::string_view name, const char* src) {
  struct stat in{};
  if (::stat(src, &in) != 0)
    return fail(StorageError::Io, strprintf("raw ring: cannot read %s: %s", src, std::strerror(errno)));
  PathBuf target;
  if (auto st = begin(epoch, name, std::uint64_t(in.st_size), target); !st) return st;
  if (auto st = copy_file_atomic(src, target); !st) return st;
  struct stat out{};
  account(epoch, ::stat(target, &out) == 0 ? std::uint64_t(out.st_size) : std::uint64_t(in.st_size));
  return {};
}

StorageStatus RawRing::store_dir(std::int64_t epoch, const char* src, const core::Deadline& deadline) {
  if (const int err = listing_.open(src))
    return fail(StorageError::Io, strprintf("raw ring: cannot list %s: %s", src, std::strerror(err)));
  PathBuf file;
  int stored = 0;
  while (const auto* e = listing_.next()) {
    if (!e->regular) continue;
    if (deadline.expired()) {
      listing_.close();
      return fail(StorageError::TimeLimit, strprintf("raw ring: time limit %lld ms reached after %d files of %s",
                                                     deadline.limit_ms(), stored, src));
    }
    std::snprintf(file, sizeof file, "%s/%.*s", src, int(e->name.size()), e->name.data());
    if (auto st = store_file(epoch, e->name, file); !st) {
      listing_.close();
      return st;
    }
    ++stored;
  }
  const int err = listing_.error();
  listing_.close();
  if (err) return fail(StorageError::Io, strprintf("raw ring: cannot list %s: %s", src, std::strerror(err)));
  return {};
}

StorageStatus RawRing::files(std::int64_t epoch, std::vector<std::string>& out) const {
  out.clear();
  std::error_code ec;
  for (const auto& f : fs::directory_iterator(epoch_dir(epoch), ec)) {
    const std::string n = f.path().filename().string();
    if (!is_temp_name(n) && f.is_regular_file()) out.push_back(n);
  }
  if (ec && ec != std::errc::no_such_file_or_directory)
    return fail(StorageError::Io, strprintf("raw ring: cannot list %s: %s", epoch_dir(epoch).c_str(), ec.message().c_str()));
  std::sort(out.begin(), out.end());
  return {};
}

}  // namespace firmware::storage
