#pragma once
// BundleLoader: an epoch bundle into the context's buffers (epoch.json into c.meta, the
// image into c.grey, the scan into c.cloud), with the image downloaded from the
// instrument written into the bundle first (image_download.hpp) and never stored when it
// does not decode. drop() removes the bundle taken this epoch from the import store.
#include <string_view>

#include "core/io/image_file.hpp"
#include "firmware/cycle/step_context.hpp"

namespace firmware::cycle {

class BundleLoader {
 public:
  StepStatus load(StepContext& c, std::string_view dir);
  static void drop(StepContext& c);

 private:
  core::io::GreyImageReader image_reader_;
};

}  // namespace firmware::cycle
