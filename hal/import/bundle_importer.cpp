#include "hal/import/bundle_importer.hpp"

#include <algorithm>

#include "core/io/epoch_bundle.hpp"
#include "core/io/jobxml.hpp"

namespace hal::import {

namespace fs = std::filesystem;

BundleImporter::BundleImporter(ImportConfig config, clock::Clock& clock) : cfg_(std::move(config)), clock_(clock) {
  seen_.reserve(cfg_.max_pending);
  problems_.reserve(cfg_.max_pending);
}

core::Status<ImportError> BundleImporter::open() {
  std::error_code ec;
  if (!fs::is_directory(cfg_.watch_dir, ec))
    return core::fail(ImportError::NotFound, cfg_.watch_dir.string() + ": import directory does not exist");
  fs::create_directories(cfg_.store_dir, ec);
  if (ec) return core::fail(ImportError::Io, cfg_.store_dir.string() + ": cannot create: " + ec.message());
  // The store holds only the bundle of the epoch in progress: what is there now was taken
  // by an epoch that a power cut stopped before it was stored (and would block a bundle of
  // the same name).
  for (fs::directory_iterator it(cfg_.store_dir, ec), end; !ec && it != end; it.increment(ec)) fs::remove_all(it->path(), ec);
  if (ec) return core::fail(ImportError::Io, cfg_.store_dir.string() + ": cannot clear: " + ec.message());
  return {};
}

namespace {

// The one *.jxl job file of an export directory, else empty and why.
fs::path find_job_file(const fs::path& dir, std::string& why) {
  std::error_code ec;
  fs::path found;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() != ".jxl" || !it->is_regular_file(ec)) continue;
    if (!found.empty()) {
      why = dir.string() + ": more than one .jxl job file";
      return {};
    }
    found = it->path();
  }
  if (ec) why = dir.string() + ": cannot list: " + ec.message();
  else if (found.empty()) why = dir.string() + ": no epoch.json and no .jxl job file";
  return found;
}

}  // namespace

std::uint64_t BundleImporter::signature(const fs::path& dir, std::string& why,
                                        std::optional<core::io::EpochMeta>* jobxml_meta) const {
  std::error_code ec;
  fs::path first = dir / "epoch.json";
  const bool bundle = fs::exists(first, ec);
  if (!bundle && (first = find_job_file(dir, why)).empty()) return 0;
  auto meta = [&]() -> core::io::IoResult<core::io::EpochMeta> {
    if (bundle) return core::io::read_epoch_meta(dir);
    auto job = core::io::read_jobxml(first);
    if (!job) return job.error();
    return core::io::jobxml_epoch_meta(*job, dir);
  }();
  if (!meta) {
    why = meta.message();
    return 0;
  }
  std::uint64_t sig = 1469598103934665603ull;  // FNV-1a over sizes and times
  for (const fs::path& f : {first, meta->image_file, meta->scan_file}) {
    const auto size = fs::file_size(f, ec);
    if (ec) {
      why = f.string() + ": " + ec.message();
      return 0;
    }
    const auto time = fs::last_write_time(f, ec).time_since_epoch().count();
    for (std::uint64_t v : {std::uint64_t(size), std::uint64_t(time)}) sig = (sig ^ v) * 1099511628211ull;
  }
  why.clear();
  if (!bundle && jobxml_meta) *jobxml_meta = std::move(*meta);
  return sig;
}

core::Result<fs::path, ImportError> BundleImporter::take(const fs::path& dir, const std::string& name,
                                                         std::optional<core::io::EpochMeta>& job) {
  std::error_code ec;
  const fs::path target = cfg_.store_dir / name;
  auto move = [&](const fs::path& from, const fs::path& to) -> core::Status<ImportError> {
    fs::rename(from, to, ec);
    if (ec) return core::fail(ImportError::Io, from.string() + " -> " + to.string() + ": cannot move: " + ec.message());
    return {};
  };
  if (!job) {
    if (auto st = move(dir, target); !st) return st.error();
    return target;
  }
  const fs::path partial = cfg_.store_dir / ("." + name + ".partial");
  fs::remove_all(partial, ec);  // left by an import that a power cut interrupted
  if (auto st = move(dir, partial); !st) return st.error();
  job->image_file = partial / job->image_file.lexically_relative(dir);
  job->scan_file = partial / job->scan_file.lexically_relative(dir);
  job->dir = partial;
  if (auto st = core::io::write_epoch_meta(*job); !st)
    return core::fail(ImportError::Io, partial.string() + ": cannot write epoch.json: " + st.message());
  if (auto st = move(partial, target); !st) return st.error();
  return target;
}

core::Result<std::optional<fs::path>, ImportError> BundleImporter::poll() {
  problems_.clear();
  std::error_code ec;
  fs::directory_iterator it(cfg_.watch_dir, ec);
  if (ec) return core::fail(ImportError::NotFound, cfg_.watch_dir.string() + ": cannot list: " + ec.message());
  // Sorted names: the oldest export (lowest name) first.
  std::vector<std::string> names;
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.' || !it->is_directory(ec)) continue;
    names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  std::erase_if(seen_, [&](const Seen& s) { return !std::binary_search(names.begin(), names.end(), s.name); });
  const auto now = clock_.now();
  for (const auto& name : names) {
    const fs::path dir = cfg_.watch_dir / name;
    std::string why;
    std::optional<core::io::EpochMeta> job;
    const std::uint64_t sig = signature(dir, why, &job);
    auto s = std::find_if(seen_.begin(), seen_.end(), [&](const Seen& x) { return x.name == name; });
    if (!why.empty()) {
      if (s != seen_.end()) seen_.erase(s);
      if (problems_.size() < cfg_.max_pending) problems_.push_back(name + ": not complete: " + why);
      continue;
    }
    if (s == seen_.end()) {
      if (seen_.size() < cfg_.max_pending) seen_.push_back({name, sig, now});
      continue;
    }
    if (s->signature != sig) {
      *s = {name, sig, now};
      continue;
    }
    if (now - s->since < cfg_.settle) continue;
    auto taken = take(dir, name, job);
    if (!taken) return taken.error();
    seen_.erase(s);
    return std::optional<fs::path>(*taken);
  }
  return std::optional<fs::path>();
}

}  // namespace hal::import
