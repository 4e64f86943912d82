#pragma once
// AcquireStep: image + scan. take_image() (checked against the image limit), the image
// downloaded where the instrument keeps it, then the importer polled until the
// instrument's export arrives as a complete bundle (acquire limit), which is loaded.
// After a failed download this epoch's scan export is taken and dropped (waiting up to
// the acquire limit), so the next epoch pairs its own image and scan.
#include "firmware/cycle/bundle_loader.hpp"
#include "firmware/cycle/step_context.hpp"

namespace firmware::cycle {

class AcquireStep {
 public:
  explicit AcquireStep(BundleLoader& loader) : loader_(loader) {}
  StepStatus run(StepContext& c);

 private:
  void drop_unpaired_export(StepContext& c);
  BundleLoader& loader_;
};

}  // namespace firmware::cycle
