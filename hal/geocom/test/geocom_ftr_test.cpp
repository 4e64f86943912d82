// The GeoCOM image download (FTR), identity, fine adjust, target type and atmospheric
// correction: GeoComInstrument through the real libserialport driver against
// SimGeoComDevice on a pty, real wire bytes both ways. Small images: fast under ASan and qemu.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "hal/geocom/codec/geocom_rpc.hpp"
#include "hal/geocom/test/geocom_on_pty.hpp"

using namespace std::chrono_literals;
using hal::geocom::sim::GeoComFault;
using hal::instrument::InstrumentError;
namespace rpc = hal::geocom::codec::rpc;

namespace {

constexpr std::array<double, 3> kPrism{10.0, 20.0, 4.5};  // E, N, H; station at origin, hi 1.5

std::vector<uint8_t> image_bytes(size_t n, uint8_t seed) {
  std::vector<uint8_t> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = uint8_t(seed + i * 7 + (i >> 8));
  return v;
}

class GeoComFtrTest : public rgbdmon_test::GeoComOnPty {
 protected:
  void SetUp() override {
    hal::geocom::sim::SimGeoComScene scene;
    scene.station = {0, 0, 0, 1.5};
    scene.targets = {kPrism};
    open("ttyMS60", scene,
         hal::geocom::GeoComConfig{.reply_timeout = 150ms, .retries = 1, .busy_delay = 10ms,
                                   .block_timeout = 300ms, .block_retries = 3});
    buffer_.assign(8192, 0);
  }

  // Stages `n` bytes, takes the image and downloads it.
  core::Result<hal::instrument::DownloadedImage, InstrumentError> take_and_download(size_t n, uint8_t seed = 1) {
    staged_ = image_bytes(n, seed);
    dev_->stage_image(staged_);
    EXPECT_TRUE(inst_->take_image().ok());
    return inst_->download_image(buffer_);
  }
  bool buffer_holds_staged(size_t n) const { return std::equal(staged_.begin(), staged_.end(), buffer_.begin()) && n == staged_.size(); }

  std::vector<uint8_t> buffer_, staged_;
};

}  // namespace

TEST_F(GeoComFtrTest, MultiBlockImageIsDownloadedThenDeleted) {
  ASSERT_TRUE(inst_->capabilities().image_download);
  auto img = take_and_download(2000);  // 450 + 450 + 450 + 450 + 200 bytes
  ASSERT_TRUE(img.ok()) << img.message();
  EXPECT_EQ(img->file(), "IMG00001.jpg");
  EXPECT_TRUE(buffer_holds_staged(img->size));
  EXPECT_EQ(dev_->requests_of(rpc::kFtrDownload), 5);
  EXPECT_EQ(dev_->requests_of(rpc::kFtrSetupDownload), 1);
  EXPECT_EQ(dev_->requests_of(rpc::kFtrAbortList), 1);  // the listing is closed
  EXPECT_EQ(dev_->card_files(), 1u);
  ASSERT_TRUE(inst_->delete_image(*img).ok());
  EXPECT_EQ(dev_->card_files(), 0u);
}

TEST_F(GeoComFtrTest, TheNewestImageOnTheCardIsTaken) {
  ASSERT_TRUE(take_and_download(300, 1).ok());  // stays on the card (not deleted)
  auto second = take_and_download(900, 2);      // exactly two blocks
  ASSERT_TRUE(second.ok()) << second.message();
  EXPECT_EQ(second->file(), "IMG00002.jpg");
  EXPECT_TRUE(buffer_holds_staged(second->size));
}

TEST_F(GeoComFtrTest, LineDroppedMidDownloadIsResumedAtTheSameBlock) {
  dev_->set_fault_filter(rpc::kFtrDownload, 2);       // blocks 1 and 2 pass,
  dev_->set_fault(GeoComFault::DropLine, 1, 80ms);  // block 3: the line drops for 80 ms
  auto img = take_and_download(2000);
  ASSERT_TRUE(img.ok()) << img.message();
  EXPECT_TRUE(buffer_holds_staged(img->size));
  EXPECT_EQ(dev_->requests_of(rpc::kFtrDownload), 6);  // block 3 asked twice
  EXPECT_EQ(inst_->resumed_downloads(), 0);            // the instrument kept its setup
  EXPECT_GE(port_->reconnects(), 1);
}

TEST_F(GeoComFtrTest, InstrumentPowerCycledMidDownloadIsSetUpAgainAndResumed) {
  dev_->set_fault_filter(rpc::kFtrDownload, 3);
  dev_->set_fault(GeoComFault::PowerCycle, 1, 80ms);  // block 4: gone, back without its setup
  auto img = take_and_download(2000);
  ASSERT_TRUE(img.ok()) << img.message();
  EXPECT_TRUE(buffer_holds_staged(img->size));
  EXPECT_EQ(inst_->resumed_downloads(), 1);
  EXPECT_EQ(dev_->requests_of(rpc::kFtrSetupDownload), 2);
}

TEST_F(GeoComFtrTest, LineGoneForGoodFailsTheDownloadNamingTheBlock) {
  dev_->set_fault_filter(rpc::kFtrDownload, 1);
  dev_->set_fault(GeoComFault::DropLine, 1, 1800ms);  // longer than all retries of a block
  auto img = take_and_download(2000);
  ASSERT_FALSE(img.ok());
  EXPECT_TRUE(img.code() == InstrumentError::Disconnected || img.code() == InstrumentError::Timeout) << img.message();
  EXPECT_NE(img.message().find("IMG00001.jpg aborted at block 2/5"), std::string::npos) << img.message();
}

TEST_F(GeoComFtrTest, BadBlockAbortsTheDownloadWithANamedError) {
  dev_->set_fault_filter(rpc::kFtrDownload, 2);
  dev_->set_fault(GeoComFault::BadBlock, 1);
  auto img = take_and_download(2000);
  ASSERT_FALSE(img.ok());
  EXPECT_EQ(img.code(), InstrumentError::Protocol);
  EXPECT_NE(img.message().find("RPC 23304"), std::string::npos) << img.message();
  EXPECT_NE(img.message().find("aborted at block 3/5"), std::string::npos) << img.message();
  EXPECT_EQ(dev_->requests_of(rpc::kFtrAbortDownload), 1);
  EXPECT_EQ(dev_->card_files(), 1u) << "the image stays on the instrument";
  dev_->set_fault_filter(0);
  auto again = inst_->download_image(buffer_);  // the next download starts clean
  ASSERT_TRUE(again.ok()) << again.message();
  EXPECT_TRUE(buffer_holds_staged(again->size));
}

TEST_F(GeoComFtrTest, WrongReturnCodeAbortsTheDownloadNamingIt) {
  dev_->set_fault_filter(rpc::kFtrDownload, 1);
  dev_->set_fault_rc(13056);
  dev_->set_fault(GeoComFault::ReturnCode, 1);
  auto img = take_and_download(2000);
  ASSERT_FALSE(img.ok());
  EXPECT_EQ(img.code(), InstrumentError::Instrument);
  EXPECT_NE(img.message().find("FTR_FILEACCESS"), std::string::npos) << img.message();
  EXPECT_NE(img.message().find("aborted at block 2/5"), std::string::npos) << img.message();
  EXPECT_EQ(dev_->requests_of(rpc::kFtrAbortDownload), 1);
}

TEST_F(GeoComFtrTest, ImageLargerThanTheBufferIsACapacityError) {
  auto img = take_and_download(9000);
  ASSERT_FALSE(img.ok());
  EXPECT_EQ(img.code(), InstrumentError::Capacity);
  EXPECT_NE(img.message().find("9000 bytes"), std::string::npos) << img.message();
  EXPECT_EQ(dev_->requests_of(rpc::kFtrDownload), 0);
}

TEST_F(GeoComFtrTest, NoImageOnTheCardIsNamed) {
  auto img = inst_->download_image(buffer_);
  ASSERT_FALSE(img.ok());
  EXPECT_EQ(img.code(), InstrumentError::Instrument);
  EXPECT_NE(img.message().find("no image"), std::string::npos) << img.message();
}

TEST_F(GeoComFtrTest, IdentityNameNumberAndFirmware) {
  auto id = inst_->identity();
  ASSERT_TRUE(id.ok()) << id.message();
  EXPECT_EQ(id->serial, "3012345");
  EXPECT_EQ(id->name, "MS60 (simulated)");
  EXPECT_EQ(id->firmware, "7.1.2");
}

TEST_F(GeoComFtrTest, FineAdjustTurnsOntoThePrismNearTheAim) {
  const double de = kPrism[0], dn = kPrism[1], dh = kPrism[2] - 1.5;
  const double hz = std::atan2(de, dn), v = std::acos(dh / std::sqrt(de * de + dn * dn + dh * dh));
  ASSERT_TRUE(inst_->position({hz + 0.004, v - 0.003}).ok());  // 5 mrad off: no distance
  EXPECT_EQ(inst_->measure().code(), InstrumentError::NoTarget);
  ASSERT_TRUE(inst_->fine_adjust().ok());
  auto m = inst_->measure();
  ASSERT_TRUE(m.ok()) << m.message();
  EXPECT_NEAR(m->hz, hz, 1e-12);
  EXPECT_NEAR(m->slope_distance, std::sqrt(de * de + dn * dn + dh * dh), 1e-9);
  ASSERT_TRUE(inst_->position({hz + 0.2, v}).ok());  // far from any prism
  auto none = inst_->fine_adjust();
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.code(), InstrumentError::NoTarget);
  EXPECT_NE(none.message().find("AUT_NO_TARGET"), std::string::npos) << none.message();
}

TEST_F(GeoComFtrTest, TargetTypeAndAtmosphericCorrection) {
  ASSERT_TRUE(inst_->set_prism_target(true).ok());
  EXPECT_EQ(dev_->target_type(), 0);
  ASSERT_TRUE(inst_->set_atmosphere(25.5, 950.0).ok());
  const auto a = dev_->atmosphere();
  EXPECT_DOUBLE_EQ(a.pressure_hpa, 950.0);
  EXPECT_DOUBLE_EQ(a.dry_c, 25.5);
  EXPECT_DOUBLE_EQ(a.lambda, 0.658e-6);  // the instrument's own wavelength, sent back
  EXPECT_FALSE(inst_->set_atmosphere(25.5, 100.0).ok());  // GRC_IVPARAM from the instrument
}

// The download's progress (watch_downloads): blocks received of the file's blocks, after
// every block, then nothing known; an observer that says stop aborts it after that block.
TEST_F(GeoComFtrTest, DownloadReportsBlocksAndStopsWhenAskedTo) {
  struct Seen {
    core::ProgressMeter meter;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> blocks;  // done, total
    size_t stop_after = 0;                                        // 0 = never
  } seen;
  seen.meter.set_observer(
      [](void* p) {
        auto& s = *static_cast<Seen*>(p);
        s.blocks.emplace_back(s.meter.done(), s.meter.total());
        return s.stop_after == 0 || s.blocks.size() < s.stop_after;
      },
      &seen);
  inst_->watch_downloads(&seen.meter);
  auto img = take_and_download(2000);  // 5 blocks
  ASSERT_TRUE(img.ok()) << img.message();
  const std::vector<std::pair<std::uint64_t, std::uint64_t>> all = {{1, 5}, {2, 5}, {3, 5}, {4, 5}, {5, 5}};
  EXPECT_EQ(seen.blocks, all);
  EXPECT_TRUE(std::isnan(seen.meter.fraction()));
  ASSERT_TRUE(inst_->delete_image(*img).ok());

  seen.blocks.clear();
  seen.stop_after = 2;
  auto stopped = take_and_download(2000, 9);
  ASSERT_FALSE(stopped.ok());
  EXPECT_EQ(stopped.code(), InstrumentError::Stopped);
  EXPECT_NE(stopped.message().find("stopped by the caller: download of IMG"), std::string::npos) << stopped.message();
  EXPECT_NE(stopped.message().find("aborted at block 2/5"), std::string::npos) << stopped.message();
  EXPECT_EQ(seen.blocks.size(), 2u);
  inst_->watch_downloads(nullptr);
  auto again = inst_->download_image(buffer_);  // the instrument still answers: it is downloaded whole
  ASSERT_TRUE(again.ok()) << again.message();
  EXPECT_TRUE(buffer_holds_staged(again->size));
}
