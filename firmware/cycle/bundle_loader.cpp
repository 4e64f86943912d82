#include "firmware/cycle/bundle_loader.hpp"

#include "core/common/directory.hpp"

namespace firmware::cycle {

using console::ControlError;
using core::fail;

StepStatus BundleLoader::load(StepContext& c, std::string_view dir) {
  if (auto st = c.meta_reader.read(dir, c.meta); !st) return fail(ControlError::Failed, st.message());
  const char* image = c.meta_reader.image_file().c_str();
  auto& download = c.download;
  const bool downloaded = download.pending();
  if (downloaded)  // the instrument's image into the scan export's bundle (image_download.hpp)
    if (auto st = download.write_into(image); !st) return fail(ControlError::Failed, "image download: " + st.message());
  if (auto st = image_reader_.read(image, c.grey); !st) {
    if (!downloaded) return fail(ControlError::Failed, st.message());
    ImageDownload::discard_file(image);  // never store an image that does not decode
    download.forget();
    return fail(ControlError::Failed, "downloaded image " + std::string(download.image().file()) + " (" +
                                          std::to_string(download.image().size) + " bytes): " + st.message());
  }
  if (downloaded)
    if (auto st = download.remove_from_instrument(*c.dev.instrument); !st)
      c.event(storage::EventLevel::Warn, "image download: the image stays on the instrument: " + st.message());
  c.cloud.origin = c.meta.station;
  if (auto st = core::io::read_point_cloud(c.meta_reader.scan_file().c_str(), c.cloud); !st)
    return fail(ControlError::Failed, st.message());
  return {};
}

void BundleLoader::drop(StepContext& c) {
  if (c.bundle.empty()) return;
  core::remove_tree(c.bundle.c_str());
  c.bundle.clear();
}

}  // namespace firmware::cycle
