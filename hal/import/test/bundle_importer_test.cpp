// The bundle importer takes a bundle only once it is complete and has stopped changing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "hal/clock/sim/sim_clock.hpp"
#include "hal/import/bundle_importer.hpp"
#include "hal/sim/test/small_epoch.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// A real contract bundle from the simulator, small.
fs::path make_bundle(const fs::path& dir) {
  EXPECT_TRUE(rgbdmon_test::write_small_epoch(dir, 3000));
  return dir;
}

TEST(BundleImporter, HalfWrittenBundleIsNotTakenUntilComplete) {
  rgbdmon_test::TempDir tmp;
  const fs::path src = make_bundle(tmp.file("src")), watch = tmp.file("watch"), store = tmp.file("store");
  fs::create_directories(watch);
  hal::clock::sim::SimClock clock;
  hal::import::BundleImporter imp({watch, store, 100ms, 8}, clock);
  ASSERT_TRUE(imp.open());

  // copied in file by file: epoch.json first, the scan half written
  const fs::path dst = watch / "epoch-01";
  fs::create_directories(dst);
  fs::copy_file(src / "epoch.json", dst / "epoch.json");
  auto r = imp.poll();
  ASSERT_TRUE(r);
  EXPECT_FALSE(*r);
  ASSERT_EQ(imp.problems().size(), 1u);
  EXPECT_NE(imp.problems()[0].find("epoch-01"), std::string::npos);
  fs::copy_file(src / "image.jpg", dst / "image.jpg");
  {
    std::ifstream in(src / "scan.ply", std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(dst / "scan.ply", std::ios::binary).write(all.data(), std::streamsize(all.size() / 2));
    clock.advance(1s);
    r = imp.poll();  // first complete-looking signature: starts the settle time
    ASSERT_TRUE(r);
    EXPECT_FALSE(*r);
    clock.advance(50ms);
    std::ofstream(dst / "scan.ply", std::ios::binary | std::ios::app).write(all.data() + all.size() / 2,
                                                                             std::streamsize(all.size() - all.size() / 2));
  }
  clock.advance(60ms);
  r = imp.poll();  // changed since: not yet
  ASSERT_TRUE(r);
  EXPECT_FALSE(*r);
  EXPECT_TRUE(fs::exists(dst));
  clock.advance(150ms);
  r = imp.poll();
  ASSERT_TRUE(r);
  ASSERT_TRUE(*r);
  EXPECT_EQ(**r, store / "epoch-01");
  EXPECT_FALSE(fs::exists(dst));
  EXPECT_TRUE(fs::exists(store / "epoch-01" / "scan.ply"));
  EXPECT_EQ(fs::file_size(store / "epoch-01" / "scan.ply"), fs::file_size(src / "scan.ply"));
  // taken once
  clock.advance(1s);
  r = imp.poll();
  ASSERT_TRUE(r);
  EXPECT_FALSE(*r);
}

TEST(BundleImporter, HiddenDirectoriesAreIgnoredAndMissingWatchDirIsAnError) {
  rgbdmon_test::TempDir tmp;
  hal::clock::sim::SimClock clock;
  hal::import::BundleImporter missing({tmp.file("nope"), tmp.file("store"), 0ms, 4}, clock);
  auto st = missing.open();
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("nope"), std::string::npos);

  const fs::path watch = tmp.file("watch");
  make_bundle(watch / ".epoch-02");  // being written; renamed into place when done
  hal::import::BundleImporter imp({watch, tmp.file("store"), 0ms, 4}, clock);
  ASSERT_TRUE(imp.open());
  for (int i = 0; i < 2; ++i) {
    auto r = imp.poll();
    ASSERT_TRUE(r);
    EXPECT_FALSE(*r);
  }
  fs::rename(watch / ".epoch-02", watch / "epoch-02");
  ASSERT_FALSE(*imp.poll());  // seen once
  auto r = imp.poll();
  ASSERT_TRUE(r);
  ASSERT_TRUE(*r);
  EXPECT_EQ(fs::path(**r).filename(), "epoch-02");
}

}  // namespace
