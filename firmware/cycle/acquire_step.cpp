#include "firmware/cycle/acquire_step.hpp"

#include "firmware/cycle/instrument_errors.hpp"

namespace firmware::cycle {

using console::ControlError;
using core::fail;

StepStatus AcquireStep::run(StepContext& c) {
  auto& dev = c.dev;
  const auto& t = c.settings;
  const auto t0 = dev.step_clock->now();
  if (auto st = dev.instrument->take_image(); !st) return fail(from_instrument(st.code()), st.message());
  if (dev.instrument->capabilities().image_download)
    if (auto st = c.download.fetch(*dev.instrument); !st) {
      drop_unpaired_export(c);
      if (c.cancelled()) return fail(ControlError::Failed, StepContext::kCancelled);
      return fail(from_instrument(st.code()), "image download: " + st.message());
    }
  if (dev.step_clock->now() - t0 > t.image)
    return fail(ControlError::Timeout, "the image took longer than " + std::to_string(t.image.count()) + " ms");
  const auto deadline = dev.step_clock->now() + t.acquire;
  for (;;) {
    if (c.cancelled()) return fail(ControlError::Failed, StepContext::kCancelled);
    c.progress();
    auto got = dev.importer->poll();
    if (!got) return fail(ControlError::Failed, got.message());
    if (*got) {
      BundleLoader::drop(c);  // a re-measurement replaces the first bundle
      c.bundle.assign(**got);
      return loader_.load(c, c.bundle.view());
    }
    if (dev.step_clock->now() > deadline) {
      std::string why = "no complete bundle in " + dev.importer->config().watch_dir.string() + " within " +
                        std::to_string(t.acquire.count()) + " ms";
      for (const auto& p : dev.importer->problems()) why += "; " + p;
      return fail(ControlError::Timeout, why);
    }
    dev.step_clock->sleep_for(t.import_poll);
  }
}

void AcquireStep::drop_unpaired_export(StepContext& c) {
  const auto deadline = c.dev.step_clock->now() + c.settings.acquire;
  for (;;) {
    auto got = c.dev.importer->poll();
    if (!got) return;
    if (*got) {
      BundleLoader::drop(c);
      c.bundle.assign(**got);
      BundleLoader::drop(c);
      return;
    }
    if (c.dev.step_clock->now() > deadline) return;
    c.dev.step_clock->sleep_for(c.settings.import_poll);
  }
}

}  // namespace firmware::cycle
