#include "firmware/cycle/reference_step.hpp"

#include <string>

#include "core/report/thumbnail.hpp"

namespace firmware::cycle {

using console::ControlError;
using core::fail;

namespace {

constexpr int kThumbnailWidth = 640;       // the office map's reference picture
constexpr size_t kThumbnailBytes = 30000;  // its JPEG at most (UplinkConfig::max_thumbnail_bytes)

}  // namespace

void ReferenceStep::reserve(size_t features) {
  features_.reserve(features);
  thumbnail_.reserve(kThumbnailBytes);
}

StepStatus ReferenceStep::load(StepContext& c, std::int64_t id) {
  const std::string name = "reference epoch " + std::to_string(id);
  if (!c.ring.has(id)) return fail(ControlError::Failed, name + ": no raw files in " + c.ring.epoch_dir(id).string());
  if (auto st = loader_.load(c, c.ring.epoch_dir(id).native()); !st) return fail(ControlError::Failed, name + ": " + st.message());
  if (auto st = c.processor->set_reference(c.input()); !st) return fail(ControlError::Failed, name + ": " + st.message());
  c.reference_id = id;
  c.ring.protect(id);
  return {};
}

StepStatus ReferenceStep::submit_geometry(StepContext& c, bool queue) {
  if (!c.dev.uplink || c.reference_id == 0) return {};
  c.processor->reference_features(features_);
  const auto& points = mapper_.geometry(features_);
  if (auto st = core::report::encode_thumbnail(c.grey, kThumbnailWidth, kThumbnailBytes, thumbnail_); !st)
    return fail(ControlError::Failed, "geometry: " + st.message());
  const auto header = mapper_.geometry_header(c);  // c.meta is the reference epoch's here
  if (auto st = c.dev.uplink->submit_geometry(header, points, thumbnail_, c.now_s() * 1000, queue); !st)
    return fail(ControlError::Failed, st.message());
  return {};
}

}  // namespace firmware::cycle
