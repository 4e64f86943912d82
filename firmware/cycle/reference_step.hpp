#pragma once
// ReferenceStep: the reference epoch. load() reads a stored epoch's raw files (the
// RawRing) and makes it the processor's reference (protected in the ring);
// submit_geometry() sends its geometry (features' ids, pixels, world positions and a
// thumbnail of c.grey, which holds the reference image then) to the uplink: queued when
// `queue`, else kept for the office's requests. Runs when a reference is set or loaded
// (start-up, the console, the first good epoch), never per epoch otherwise.
#include <cstdint>
#include <vector>

#include "core/common/bounded_vector.hpp"
#include "firmware/cycle/bundle_loader.hpp"
#include "firmware/cycle/record_mapper.hpp"
#include "firmware/cycle/step_context.hpp"

namespace firmware::cycle {

class ReferenceStep {
 public:
  ReferenceStep(BundleLoader& loader, RecordMapper& mapper) : loader_(loader), mapper_(mapper) {}
  void reserve(size_t features);

  StepStatus load(StepContext& c, std::int64_t id);
  StepStatus submit_geometry(StepContext& c, bool queue);

 private:
  BundleLoader& loader_;
  RecordMapper& mapper_;
  core::BoundedVector<core::pipeline::ReferenceFeature> features_;
  std::vector<std::uint8_t> thumbnail_;
};

}  // namespace firmware::cycle
