// The epoch cycle on the simulated board: the real drivers (GeoCOM, Modbus, termios serial)
// against the simulated devices over pseudo-terminals, small images for speed.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "core/wire/record_codec.hpp"
#include "firmware/cycle/epoch_cycle.hpp"
#include "firmware/config/board_mapping.hpp"
#include "board/sim/sim_board.hpp"
#include "hal/geocom/codec/geocom_rpc.hpp"
#include "firmware/uplink/outbox.hpp"
#include "firmware/uplink/uplink.hpp"
#include "tests/firmware/cycle/no_broker.hpp"
#include "tests/firmware/cycle/sim_config.hpp"
#include "tests/firmware/cycle/stored_events.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace firmware;

firmware::config::Config small_config() { return rgbdmon_test::small_sim_config("test"); }

// Board, storage and cycle in one temporary data directory.
struct Rig {
  rgbdmon_test::TempDir tmp;
  fs::path data;
  firmware::config::Config cfg = small_config();
  storage::Storage db;
  storage::RawRing ring;
  std::unique_ptr<board::sim::SimBoard> board;
  std::unique_ptr<cycle::EpochCycle> cycle;

  explicit Rig(board::sim::SimBoardOptions opt = {}, std::function<void(cycle::CycleSettings&)> tune = {})
      : data(tmp.file("data")) {
    fs::create_directories(data);
    EXPECT_TRUE(db.open(data / "rgbdmon.db"));
    EXPECT_TRUE(ring.open(data / "raw", 64u << 20, 32));
    board = std::make_unique<board::sim::SimBoard>(firmware::config::board_settings(cfg), data,
                                                   rgbdmon_test::quick_board_options(opt));
    auto st = board->start();
    EXPECT_TRUE(st) << (st ? "" : st.message());
    cycle::CycleSettings s = rgbdmon_test::quick_cycle_settings();
    if (tune) tune(s);
    cycle = std::make_unique<cycle::EpochCycle>(cfg, board->devices(), db, ring, data, s);
    auto cs = cycle->start();
    EXPECT_TRUE(cs) << (cs ? "" : cs.message());
  }
  bool has_event(const std::string& part) { return rgbdmon_test::has_event(db, part); }
};

TEST(EpochCycle, SeveralEpochsAgainstTheFirst) {
  board::sim::SimBoardOptions opt;
  opt.loads_mm = {0, 4, 8};
  Rig r(opt);
  std::vector<cycle::StoredEpoch> got;
  for (int i = 0; i < 3; ++i) {
    if (i) r.cycle->sleep_until_next();
    got.push_back(r.cycle->run_epoch_now());
    EXPECT_FALSE(r.board->gpio().level("INSTR_PWR")) << "instrument powered down after the epoch";
  }
  for (const auto& e : got) EXPECT_EQ(e.record.status, "ok") << e.record.reason;
  EXPECT_TRUE(got[0].reference);
  EXPECT_EQ(r.cycle->reference_epoch(), got[0].record.id);
  ASSERT_TRUE(got[1].record.mean_dh_mm && got[2].record.mean_dh_mm);
  EXPECT_GT(got[1].record.features, 100);
  EXPECT_GT(std::abs(*got[2].record.mean_dh_mm), std::abs(*got[1].record.mean_dh_mm));
  ASSERT_TRUE(got[2].record.lvdt_mm);
  EXPECT_NEAR(*got[2].record.lvdt_mm, 8.0, 0.05);
  EXPECT_EQ(*r.db.result_count(got[2].record.id), got[2].record.features);
  EXPECT_TRUE(r.ring.has(got[0].record.id));
  EXPECT_EQ(r.board->station().exports(), 3 + int(got[1].remeasured) + int(got[2].remeasured));
  // the schedule runs on the simulated clock: two intervals passed
  EXPECT_GE(r.board->schedule_clock().now().time_since_epoch(), std::chrono::seconds(2 * 3600));
}

TEST(EpochCycle, StationMovedBeyondToleranceIsFlaggedAndRecorded) {
  board::sim::SimBoardOptions opt;
  opt.loads_mm = {0};
  opt.prisms = {{10.0, 25.010, 1.5}, {-8.0, 24.0, 1.2}, {0.5, 30.0, 3.0}};  // CP1 10 mm off
  Rig r(opt);
  const auto e = r.cycle->run_epoch_now();
  EXPECT_EQ(e.record.status, "flagged");
  EXPECT_NE(e.record.reason.find("CP1"), std::string::npos) << e.record.reason;
  EXPECT_EQ(e.record.reason.find("CP2"), std::string::npos) << e.record.reason;
  EXPECT_TRUE(r.has_event("station check: station moved"));
  EXPECT_EQ(r.board->station().exports(), 0) << "no image taken";
  auto stored = r.db.epoch(e.record.id);
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->status, "flagged");
}

TEST(EpochCycle, SilentInstrumentTimesOutThenIsPowerCycledAndRecovers) {
  board::sim::SimBoardOptions opt;
  opt.loads_mm = {0, 2};
  Rig r(opt);
  ASSERT_EQ(r.cycle->run_epoch_now().record.status, "ok");
  r.board->geocom().set_fault(hal::geocom::sim::GeoComFault::Silent, 1000);
  r.cycle->sleep_until_next();
  const auto failed = r.cycle->run_epoch_now();
  EXPECT_EQ(failed.record.status, "failed");
  EXPECT_NE(failed.record.reason.find("wait for instrument"), std::string::npos) << failed.record.reason;
  EXPECT_TRUE(r.has_event("wait for instrument"));
  r.board->geocom().set_fault(hal::geocom::sim::GeoComFault::None, 0);
  r.cycle->sleep_until_next();
  const auto next = r.cycle->run_epoch_now();
  EXPECT_EQ(next.record.status, "ok") << next.record.reason;
  EXPECT_TRUE(r.has_event("power-cycling"));
}

TEST(EpochCycle, LvdtWithoutProbeIsRecordedNeverANumber) {
  board::sim::SimBoardOptions opt;
  opt.loads_mm = {0, 2};
  Rig r(opt);
  ASSERT_EQ(r.cycle->run_epoch_now().record.status, "ok");
  r.board->station().set_lvdt_fault(hal::lvdt::LvdtStatus::NoProbe);
  r.cycle->sleep_until_next();
  const auto e = r.cycle->run_epoch_now();
  EXPECT_EQ(e.record.status, "ok") << e.record.reason;
  EXPECT_FALSE(e.record.lvdt_mm.has_value());
  EXPECT_TRUE(r.has_event("no probe"));
  auto lv = r.cycle->read_lvdt();
  ASSERT_TRUE(lv);
  EXPECT_EQ((*lv)[0].state, firmware::console::LvdtState::NoProbe);
  EXPECT_FALSE((*lv)[0].mm.has_value());
}

TEST(EpochCycle, CorruptedGeoComReplyIsRetriedByTheNextPing) {
  board::sim::SimBoardOptions opt;
  opt.loads_mm = {0};
  Rig r(opt);
  r.board->geocom().set_fault(hal::geocom::sim::GeoComFault::Garbage, 1);
  const auto e = r.cycle->run_epoch_now();
  EXPECT_EQ(e.record.status, "ok") << e.record.reason;
  // and the console's commands reach the instrument through the same cycle
  auto ping = r.cycle->ping_instrument();
  EXPECT_TRUE(ping) << (ping ? "" : ping.message());
  auto check = r.cycle->check_station();
  ASSERT_TRUE(check) << (check ? "" : check.message());
  EXPECT_TRUE(check->ok);
  ASSERT_EQ(check->points.size(), 3u);
  for (const auto& p : check->points) EXPECT_LT(p.deviation_mm, 0.5) << p.name;
}

}  // namespace

namespace {

using rgbdmon_test::NoBroker;

namespace fs = std::filesystem;
using namespace firmware;

TEST(EpochCycle, ResultsAreQueuedInTheOutboxWhileTheLinkIsDown) {
  rgbdmon_test::TempDir tmp;
  const fs::path data = tmp.file("data");
  fs::create_directories(data);
  auto cfg = small_config();
  storage::Storage db;
  ASSERT_TRUE(db.open(data / "rgbdmon.db"));
  storage::RawRing ring;
  ASSERT_TRUE(ring.open(data / "raw", 64u << 20, 32));
  board::sim::SimBoardOptions opt;
  opt.loads_mm = {0, 2};
  opt.scan_points = 40000;
  board::sim::SimBoard board(firmware::config::board_settings(cfg), data, opt);
  ASSERT_TRUE(board.start());
  NoBroker channel;
  uplink::Outbox outbox;
  ASSERT_TRUE(outbox.open(db.handle(), db.file().string()));  // the cycle's transaction covers it
  uplink::MqttSession session(channel, {"test", "broker.invalid", 8883});
  uplink::Uplink link(outbox, session, {});
  cycle::CycleDevices devices = board.devices();
  devices.uplink = &link;
  cycle::CycleSettings s;
  s.reports = false;
  s.power_settle = std::chrono::milliseconds(10);
  cycle::EpochCycle cyc(cfg, devices, db, ring, data, s);
  ASSERT_TRUE(cyc.start());
  ASSERT_EQ(cyc.run_epoch_now().record.status, "ok");
  cyc.sleep_until_next();
  const auto e = cyc.run_epoch_now();
  ASSERT_EQ(e.record.status, "ok") << e.record.reason;
  auto pending = outbox.pending();
  ASSERT_TRUE(pending);
  EXPECT_EQ(*pending, 4) << "reference summary and geometry (rgbdmon/1.1), then summary + points";
}

// Three LVDTs on one 8N2 bus (three slaves, float32 / int16 on 0x04 / int32 word-swapped):
// every channel is read each epoch and travels in the uplink summary; one channel's
// silence or exception is that channel's empty value and a named warning, the epoch ok.
TEST(EpochCycle, EveryLvdtChannelIsRecordedAndAFaultyChannelIsAWarning) {
  rgbdmon_test::TempDir tmp;
  const fs::path data = tmp.file("data");
  fs::create_directories(data);
  auto cfg = small_config();
  cfg.lvdt.framing = "8N2";
  rgbdmon_test::three_lvdt_channels(cfg.lvdt);
  cfg.lvdt.channels[2].type = "int32";
  cfg.lvdt.channels[2].word_order = "lsw_first";
  cfg.lvdt.channels[2].scale = 0.0001;
  storage::Storage db;
  ASSERT_TRUE(db.open(data / "rgbdmon.db"));
  storage::RawRing ring;
  ASSERT_TRUE(ring.open(data / "raw", 64u << 20, 32));
  board::sim::SimBoardOptions opt;
  opt.loads_mm = {0, 2, 4};
  opt.scan_points = 40000;
  board::sim::SimBoard board(firmware::config::board_settings(cfg), data, opt);
  ASSERT_TRUE(board.start());
  NoBroker channel;
  uplink::Outbox outbox;
  ASSERT_TRUE(outbox.open(db.handle(), db.file().string()));
  uplink::MqttSession session(channel, {"test", "broker.invalid", 8883});
  uplink::Uplink link(outbox, session, {});
  cycle::CycleDevices devices = board.devices();
  ASSERT_EQ(devices.lvdt_count, 3u);
  devices.uplink = &link;
  cycle::CycleSettings s;
  s.reports = false;
  s.power_settle = std::chrono::milliseconds(10);
  cycle::EpochCycle cyc(cfg, devices, db, ring, data, s);
  ASSERT_TRUE(cyc.start());
  const auto first = cyc.run_epoch_now();
  ASSERT_EQ(first.record.status, "ok") << first.record.reason;
  ASSERT_TRUE(first.record.lvdt_mm);  // the epochs table: the first channel
  auto lv = cyc.read_lvdt();
  ASSERT_TRUE(lv) << lv.message();
  ASSERT_EQ(lv->size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ((*lv)[i].id, cfg.lvdt.channels[i].id);
    EXPECT_EQ((*lv)[i].state, firmware::console::LvdtState::Ok);
    ASSERT_TRUE((*lv)[i].mm);
    EXPECT_NEAR(*(*lv)[i].mm, *first.record.lvdt_mm, 0.001) << (*lv)[i].id;  // all on the beam's LVDT
  }

  board.lvdt_device().state(1).set_silent(true);  // MID's cable cut
  cyc.sleep_until_next();
  const auto second = cyc.run_epoch_now();
  EXPECT_EQ(second.record.status, "ok") << second.record.reason;
  EXPECT_TRUE(rgbdmon_test::has_event(db, "lvdt: MID error"));
  board.lvdt_device().state(1).set_silent(false);
  board.lvdt_device().set_exception(0x04, 2, 3);  // EAST's conditioner refuses (both reads)
  cyc.sleep_until_next();
  const auto third = cyc.run_epoch_now();
  EXPECT_EQ(third.record.status, "ok") << third.record.reason;
  EXPECT_TRUE(rgbdmon_test::has_event(db, "lvdt: EAST error"));
  EXPECT_TRUE(rgbdmon_test::has_event(db, "exception 4 from slave 3"));

  // The summaries in the outbox: 3, then WEST + EAST, then WEST + MID.
  std::vector<std::vector<std::string>> ids;
  uplink::OutboxRecord rec;
  for (;;) {
    auto due = outbox.next_due(INT64_MAX, rec);
    ASSERT_TRUE(due);
    if (!*due) break;
    core::wire::EpochSummary sum;
    if (core::wire::decode_summary(rec.payload, sum)) {
      ids.emplace_back();
      for (size_t i = 0; i < sum.lvdt_count; ++i) ids.back().push_back(sum.lvdt[i].id);
    }
    ASSERT_TRUE(outbox.remove(rec.id));
  }
  const std::vector<std::vector<std::string>> want = {{"WEST", "MID", "EAST"}, {"WEST", "EAST"}, {"WEST", "MID"}};
  EXPECT_EQ(ids, want);
}

}  // namespace

// The MS60 path: the image over GeoCOM FTR from the simulated instrument's card, the scan
// as its export; nobody drops a bundle by hand.
TEST(EpochCycle, EpochsCompleteWithTheImageDownloadedOverFtr) {
  board::sim::SimBoardOptions opt;
  opt.loads_mm = {0, 4};
  Rig r(opt);
  ASSERT_EQ(r.cfg.instrument.image, "ftr");
  ASSERT_TRUE(r.board->station().capabilities().image_download);
  for (int i = 0; i < 2; ++i) {
    if (i) r.cycle->sleep_until_next();
    const auto e = r.cycle->run_epoch_now();
    EXPECT_EQ(e.record.status, "ok") << e.record.reason;
  }
  auto& dev = r.board->geocom();
  EXPECT_GE(dev.requests_of(hal::geocom::codec::rpc::kFtrDownload), 2 * 20) << "a multi-block image per epoch";
  EXPECT_EQ(dev.requests_of(hal::geocom::codec::rpc::kFtrDelete), 2);
  EXPECT_EQ(dev.card_files(), 0u) << "each image deleted on the instrument after it decoded";
  EXPECT_EQ(dev.target_type(), 0) << "BAP_SetTargetType: prism, for the control points";
  EXPECT_GE(dev.requests_of(hal::geocom::codec::rpc::kAutFineAdjust), 3);
  EXPECT_DOUBLE_EQ(dev.atmosphere().pressure_hpa, r.cfg.instrument.pressure_hpa);
  auto ping = r.cycle->ping_instrument();
  ASSERT_TRUE(ping) << ping.message();
  EXPECT_EQ(ping->model, "MS60 (simulated), instrument no. 3012345");
  EXPECT_EQ(ping->firmware, "7.1.2");
}

TEST(EpochCycle, LineDroppedInTheMiddleOfAnImageDownloadIsResumed) {
  board::sim::SimBoardOptions opt;
  opt.loads_mm = {0};
  Rig r(opt);
  r.board->geocom().set_fault_filter(hal::geocom::codec::rpc::kFtrDownload, 10);
  r.board->geocom().set_fault(hal::geocom::sim::GeoComFault::DropLine, 1, std::chrono::milliseconds(60));
  const auto e = r.cycle->run_epoch_now();
  EXPECT_EQ(e.record.status, "ok") << e.record.reason;
  EXPECT_EQ(r.board->geocom().card_files(), 0u);
}

TEST(EpochCycle, BadImageBlockFailsTheEpochAndStoresNoImage) {
  board::sim::SimBoardOptions opt;
  opt.loads_mm = {0, 2};
  Rig r(opt);
  r.board->geocom().set_fault_filter(hal::geocom::codec::rpc::kFtrDownload, 5);
  r.board->geocom().set_fault(hal::geocom::sim::GeoComFault::BadBlock, 1);
  const auto failed = r.cycle->run_epoch_now();
  EXPECT_EQ(failed.record.status, "failed");
  EXPECT_NE(failed.record.reason.find("image download"), std::string::npos) << failed.record.reason;
  EXPECT_NE(failed.record.reason.find("aborted at block 6/"), std::string::npos) << failed.record.reason;
  EXPECT_TRUE(r.has_event("aborted at block 6/"));
  EXPECT_FALSE(r.ring.has(failed.record.id)) << "no raw files (no image) of the failed epoch";
  EXPECT_EQ(r.board->geocom().card_files(), 1u) << "the image stays on the instrument";
  // The failed epoch's scan export was dropped: the next epoch pairs its own image and scan.
  r.board->geocom().set_fault_filter(0);
  r.cycle->sleep_until_next();
  const auto next = r.cycle->run_epoch_now();
  EXPECT_EQ(next.record.status, "ok") << next.record.reason;
}

// #15 item 1: a long step's progress, at most once per interval, and a cancelled epoch.
TEST(EpochCycle, LongStepsReportProgressAtMostOncePerInterval) {
  board::sim::SimBoardOptions opt;
  opt.loads_mm = {0, 4};
  Rig r(opt, [](cycle::CycleSettings& s) { s.progress = std::chrono::milliseconds(20); });
  struct Line {
    std::string step;
    std::chrono::milliseconds elapsed;
  };
  std::vector<Line> lines;
  r.cycle->set_progress([&](const cycle::Progress& p) { lines.push_back({p.step, p.elapsed}); });
  ASSERT_EQ(r.cycle->run_epoch_now().record.status, "ok");
  r.cycle->sleep_until_next();
  lines.clear();
  const auto e = r.cycle->run_epoch_now();
  ASSERT_EQ(e.record.status, "ok") << e.record.reason;
  int process = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    process += lines[i].step == "process";
    EXPECT_GE(lines[i].elapsed.count(), 20) << lines[i].step << ": the first line one interval after the start";
    if (i && lines[i].step == lines[i - 1].step) {
      EXPECT_GE((lines[i].elapsed - lines[i - 1].elapsed).count(), 20) << lines[i].step << " line " << i;
    }
  }
  EXPECT_GE(process, 2) << "progress lines while the epoch is processed";
}

TEST(EpochCycle, CancelledWhileProcessingIsStoredAsCancelledAndTheNextEpochRuns) {
  board::sim::SimBoardOptions opt;
  opt.loads_mm = {0, 4, 4};
  Rig r(opt, [](cycle::CycleSettings& s) { s.progress = std::chrono::milliseconds(20); });
  const auto ref = r.cycle->run_epoch_now();
  ASSERT_EQ(ref.record.status, "ok");
  r.cycle->cancel();  // no epoch running: nothing to cancel
  r.cycle->sleep_until_next();
  r.cycle->set_progress([&](const cycle::Progress& p) {
    if (std::string(p.step) == "process") r.cycle->cancel();
  });
  const auto e = r.cycle->run_epoch_now();
  EXPECT_EQ(e.record.status, "cancelled");
  EXPECT_EQ(e.record.reason, "process: cancelled");
  EXPECT_FALSE(e.record.mean_dh_mm.has_value());
  auto stored = r.db.epoch(e.record.id);
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->status, "cancelled");
  EXPECT_EQ(*r.db.result_count(e.record.id), 0);
  EXPECT_TRUE(r.has_event("process: cancelled"));
  EXPECT_FALSE(r.board->gpio().level("INSTR_PWR")) << "instrument powered down after a cancelled epoch";
  EXPECT_FALSE(r.db.set_reference(e.record.id)) << "a cancelled epoch cannot be the reference";
  r.cycle->set_progress(nullptr);
  r.cycle->sleep_until_next();
  const auto next = r.cycle->run_epoch_now();
  EXPECT_EQ(next.record.status, "ok") << next.record.reason;
  EXPECT_GT(next.record.features, 100);
  EXPECT_EQ(r.cycle->reference_epoch(), ref.record.id);
}

// The owner's hook runs after each step, still in it: a cancel taken there is that step's
// (the console said "cancelling the epoch in step station check"), and no later step runs.
TEST(EpochCycle, CancelledBetweenStepsRunsNoFurtherStep) {
  board::sim::SimBoardOptions opt;
  opt.loads_mm = {0};
  Rig r(opt);
  r.cycle->set_between_steps([&] {
    if (r.cycle->state() == cycle::CycleState::StationCheck) r.cycle->cancel();
  });
  const auto e = r.cycle->run_epoch_now();
  EXPECT_EQ(e.record.status, "cancelled");
  EXPECT_EQ(e.record.reason, "station check: cancelled");
  EXPECT_EQ(r.board->station().exports(), 0) << "no image taken";
  EXPECT_EQ(r.cycle->reference_epoch(), 0) << "a cancelled epoch does not become the reference";
  EXPECT_FALSE(r.board->gpio().level("INSTR_PWR"));
}
