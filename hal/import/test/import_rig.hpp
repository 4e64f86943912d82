#pragma once
// The set-up the import tests share: a watched directory and a store in a temporary
// directory, a BundleImporter on a SimClock (100 ms settle time, 8 bundles), and the check
// of a poll that takes nothing and reports one problem.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "hal/clock/sim/sim_clock.hpp"
#include "hal/import/bundle_importer.hpp"
#include "tests/support/temp_dir.hpp"

namespace rgbdmon_test {

struct ImportRig {
  TempDir tmp;
  std::filesystem::path watch = tmp.file("watch"), store = tmp.file("store");
  hal::clock::sim::SimClock clock;
  hal::import::BundleImporter imp{{watch, store, std::chrono::milliseconds(100), 8}, clock};

  // One poll: nothing is taken, and the one problem it reports contains `part`.
  ::testing::AssertionResult polls_nothing_with_problem(const std::string& part) {
    auto r = imp.poll();
    if (!r) return ::testing::AssertionFailure() << "poll failed: " << r.message();
    if (*r) return ::testing::AssertionFailure() << "took " << **r;
    if (imp.problems().size() != 1u) return ::testing::AssertionFailure() << imp.problems().size() << " problems";
    if (imp.problems()[0].find(part) == std::string::npos)
      return ::testing::AssertionFailure() << "the problem is: " << imp.problems()[0];
    return ::testing::AssertionSuccess();
  }
};

}  // namespace rgbdmon_test
