#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "firmware/config/config_loader.hpp"
#include "firmware/config/config_schema.hpp"
#include "core/config/ini_document.hpp"

using namespace firmware::config;

namespace {

// A complete, valid site file (the board part included).
const char* kGood = R"(# test site
[appliance]
id = bridge-17
data_dir = /var/lib/rgbdmon
schedule_interval_s = 1800   # every half hour
raw_quota_mb = 512

[station]
tolerance_mm = 2.5
point = CP1 512345.678 5012345.678 210.5
point = CP2 512355.000 5012340.000 211.0

[alarm]
dh_limit_mm = 4
significance = 0.01

[capacities]
image_width = 2592
image_height = 1944
scan_points = 400000
features = 20000

[instrument]
protocol = geocom
path = /dev/ttyUSB0
baud = 115200

[lvdt]
protocol = modbus
path = /dev/ttyUSB1
register = 2
word_order = lsw_first
scale = 0.5

[gpio]
instrument_power = INSTR_PWR
sensor_power = SENS_PWR
status_led = LED
alarm_out = ALARM
wake_in = WAKE

[uplink]
host = office.example.org
window = 22:00-04:00
)";

ConfigResult<Config> build(const std::string& text, const char* name = "site.conf") {
  auto d = IniDocument::parse(text, name);
  if (!d) return from_ini(d.error());
  const IniDocument* docs[] = {&d.value()};
  return build_config(docs);
}

// Replaces the first line starting with `key` (or appends `line` to the text).
std::string with(std::string text, const std::string& key, const std::string& line) {
  const size_t p = text.find("\n" + key);
  if (p == std::string::npos) return text + line + "\n";
  const size_t e = text.find('\n', p + 1);
  return text.replace(p + 1, e - p - 1, line);
}

std::string without(std::string text, const std::string& key) {
  const size_t p = text.find("\n" + key);
  const size_t e = text.find('\n', p + 1);
  return text.erase(p + 1, e - p);
}

}  // namespace

TEST(Ini, ParsesSectionsKeysCommentsAndRepeats) {
  auto d = IniDocument::parse("; top\n[a]\nx = 1 # c\n\n  y=two words\n[b]\nx = 3\nx = 4\n", "f.conf");
  ASSERT_TRUE(d) << d.message();
  ASSERT_EQ(d->entries().size(), 4u);
  EXPECT_EQ(d->find("a", "x")->value, "1");
  EXPECT_EQ(d->find("a", "y")->value, "two words");
  EXPECT_EQ(d->find("b", "x")->value, "4");
  EXPECT_EQ(d->find("b", "x")->line, 8);
  EXPECT_EQ(d->find("a", "z"), nullptr);
}

TEST(Ini, SyntaxErrorsNameFileAndLine) {
  const struct {
    const char* text;
    const char* expect;
  } cases[] = {
      {"[a]\nnot a pair\n", "f.conf:2: expected 'key = value'"},
      {"x = 1\n", "f.conf:1: key 'x' before any [section]"},
      {"[a\n", "f.conf:1: bad section header"},
      {"[a]\nBad-Key = 1\n", "f.conf:2: bad key 'Bad-Key'"},
      {"[a]\n[B]\n", "f.conf:2: bad section header '[B]'"},
  };
  for (const auto& c : cases) {
    auto d = IniDocument::parse(c.text, "f.conf");
    ASSERT_FALSE(d) << c.text;
    EXPECT_EQ(d.code(), core::config::IniError::Syntax);
    EXPECT_NE(d.message().find(c.expect), std::string::npos) << d.message();
  }
  auto longline = IniDocument::parse("[a]\nx = " + std::string(600, 'v') + "\n", "f.conf");
  ASSERT_FALSE(longline);
  EXPECT_NE(longline.message().find("f.conf:2: line longer than 512"), std::string::npos);
}

TEST(Ini, SetKeepsCommentsAndAppends) {
  auto d = IniDocument::parse("# head\n[a]\nx = 1  # keep\n# tail\n[b]\ny = 2\n", "f.conf");
  ASSERT_TRUE(d);
  d->set("a", "x", "5");
  d->set("a", "z", "6");
  d->set("c", "w", "7");
  EXPECT_EQ(d->text(), "# head\n[a]\nx = 5\nz = 6\n# tail\n[b]\ny = 2\n\n[c]\nw = 7\n");
  EXPECT_EQ(d->find("c", "w")->value, "7");
}

TEST(Config, GoodFileGivesEveryValue) {
  auto c = build(kGood);
  ASSERT_TRUE(c) << c.message();
  EXPECT_EQ(c->appliance_id, "bridge-17");
  EXPECT_EQ(c->schedule_interval_s, 1800);
  EXPECT_EQ(c->raw_quota_mb, 512);
  EXPECT_EQ(c->reference_epoch, 0);  // default
  EXPECT_DOUBLE_EQ(c->station_tolerance_mm, 2.5);
  ASSERT_EQ(c->control_points.size(), 2u);
  EXPECT_EQ(c->control_points[1].name, "CP2");
  EXPECT_DOUBLE_EQ(c->control_points[0].x, 512345.678);
  EXPECT_DOUBLE_EQ(c->control_points[0].y, 5012345.678);
  EXPECT_DOUBLE_EQ(c->alarm_dh_limit_mm, 4);
  EXPECT_DOUBLE_EQ(c->alarm_significance, 0.01);
  EXPECT_EQ(c->capacities.image_width, 2592);
  EXPECT_EQ(c->capacities.queue_depth, 64);  // default
  EXPECT_EQ(c->instrument.protocol, "geocom");
  EXPECT_EQ(c->lvdt.reg, 2);
  EXPECT_EQ(c->lvdt.word_order, "lsw_first");
  EXPECT_DOUBLE_EQ(c->lvdt.scale, 0.5);
  EXPECT_EQ(c->lvdt.baud, 9600);
  EXPECT_EQ(c->gpio.chip, "gpiochip0");
  EXPECT_EQ(c->gpio.alarm_out, "ALARM");
  EXPECT_EQ(c->uplink.port, 8883);
  EXPECT_EQ(c->uplink.window_start_min, 22 * 60);
  EXPECT_EQ(c->uplink.window_end_min, 4 * 60);
  EXPECT_EQ(c->console.pin_attempts, 3);
}

TEST(Config, EveryFieldErrorNamesFileLineFieldAndRange) {
  const struct {
    const char* key;
    const char* line;
    ConfigError code;
    const char* expect;
  } cases[] = {
      {"schedule_interval_s", "schedule_interval_s = 10", ConfigError::OutOfRange,
       "site.conf:5: [appliance] schedule_interval_s = '10': out of range (allowed: integer 60 .. 604800 s)"},
      {"schedule_interval_s", "schedule_interval_s = often", ConfigError::BadValue,
       "site.conf:5: [appliance] schedule_interval_s = 'often': not an integer"},
      {"raw_quota_mb", "raw_quota_mb = 1.5", ConfigError::BadValue, "[appliance] raw_quota_mb = '1.5': not an integer"},
      {"id", "id = abcdefghijklmnopqrstuvwxyz0123456789", ConfigError::OutOfRange,
       "site.conf:3: [appliance] id = 'abcdefghijklmnopqrstuvwxyz0123456789': wrong length (allowed: text of 1 .. 32"},
      {"tolerance_mm", "tolerance_mm = 0", ConfigError::OutOfRange,
       "site.conf:9: [station] tolerance_mm = '0': out of range (allowed: number 0.1 .. 100 mm)"},
      {"dh_limit_mm", "dh_limit_mm = nan", ConfigError::BadValue, "[alarm] dh_limit_mm = 'nan': not a number"},
      {"significance", "significance = 0.9", ConfigError::OutOfRange,
       "[alarm] significance = '0.9': out of range (allowed: number 0.0001 .. 0.5)"},
      {"image_width", "image_width = 99999", ConfigError::OutOfRange,
       "[capacities] image_width = '99999': out of range (allowed: integer 16 .. 16384 px)"},
      {"protocol = geocom", "protocol = telnet", ConfigError::OutOfRange,
       "[instrument] protocol = 'telnet': not a known choice (allowed: one of geocom|bundle|sim)"},
      {"baud = 115200", "baud = 12345", ConfigError::OutOfRange,
       "[instrument] baud = '12345': out of range (allowed: one of 1200|2400"},
      {"register", "register = 70000", ConfigError::OutOfRange, "[lvdt] register = '70000': out of range"},
      {"word_order", "word_order = middle", ConfigError::OutOfRange, "[lvdt] word_order = 'middle': not a known choice"},
      {"window", "window = 25:00-04:00", ConfigError::BadValue,
       "[uplink] window = '25:00-04:00': not a time window (allowed: HH:MM-HH:MM"},
      {"point = CP2", "point = CP2 1 2", ConfigError::BadValue, "site.conf:11: [station] point = 'CP2 1 2': expected 4 fields"},
      {"point = CP2", "point = CP1 1 2 3", ConfigError::BadValue, "[station] point = 'CP1 1 2 3': duplicate name"},
      {"point = CP2", "point = CP2 1 x 3", ConfigError::BadValue, "a coordinate is not a number"},
  };
  for (const auto& c : cases) {
    auto r = build(with(kGood, c.key, c.line));
    ASSERT_FALSE(r) << c.line;
    EXPECT_EQ(r.code(), c.code) << c.line << ": " << r.message();
    EXPECT_NE(r.message().find(c.expect), std::string::npos) << r.message();
  }
}

TEST(Config, MissingRequiredFieldsAreNamed) {
  for (const char* key : {"id", "data_dir", "image_width", "features", "instrument_power", "wake_in"}) {
    auto r = build(without(kGood, key));
    ASSERT_FALSE(r) << key;
    EXPECT_EQ(r.code(), ConfigError::Missing);
    EXPECT_NE(r.message().find(std::string("] ") + key + " is missing (required; allowed:"), std::string::npos)
        << r.message();
    EXPECT_NE(r.message().find("site.conf"), std::string::npos);
  }
}

TEST(Config, UnknownKeysAndSectionsAreErrors) {
  auto r = build(std::string(kGood) + "[alarm]\ndh_limt_mm = 3\n");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.code(), ConfigError::UnknownKey);
  EXPECT_NE(r.message().find("site.conf:46: unknown key [alarm] dh_limt_mm (known in [alarm]: dh_limit_mm, "
                             "significance)"),
            std::string::npos)
      << r.message();
  auto s = build(std::string(kGood) + "[wifi]\nssid = x\n");
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("unknown section [wifi] (known: [appliance]"), std::string::npos) << s.message();
}

TEST(Config, AFieldSetTwiceInOneFileIsAnErrorNamingBothLines) {
  // kGood sets [alarm] dh_limit_mm on one line; a second [alarm] section sets it again
  auto r = build(std::string(kGood) + "[alarm]\ndh_limit_mm = 3\n");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.code(), ConfigError::Duplicate);
  EXPECT_NE(r.message().find("site.conf:46: [alarm] dh_limit_mm is set twice in this file (first at line "),
            std::string::npos)
      << r.message();
  EXPECT_NE(r.message().find("only [station] point and [lvdt] channel repeat"), std::string::npos) << r.message();
  // [station] point repeats by design (kGood has two)
  EXPECT_TRUE(build(kGood)) << build(kGood).message();
}

TEST(Config, LaterFileOverridesEarlierAndPointsComeFromOneFile) {
  auto board = IniDocument::parse("[capacities]\nimage_width = 640\nimage_height = 480\n[station]\npoint = B 0 0 0\n",
                                  "board.conf");
  auto site = IniDocument::parse(without(without(kGood, "image_width"), "image_height"), "site.conf");
  ASSERT_TRUE(board && site);
  const IniDocument* docs[] = {&board.value(), &site.value()};
  auto c = build_config(docs);
  ASSERT_TRUE(c) << c.message();
  EXPECT_EQ(c->capacities.image_width, 640);
  EXPECT_EQ(c->capacities.features, 20000);
  ASSERT_EQ(c->control_points.size(), 2u);  // the site's list replaces the board's
  EXPECT_EQ(c->control_points[0].name, "CP1");
}

TEST(Config, CheckValueAndRender) {
  EXPECT_TRUE(check_value("alarm", "dh_limit_mm", "7.5"));
  auto bad = check_value("alarm", "dh_limit_mm", "9999");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.message(), "[alarm] dh_limit_mm = '9999': out of range (allowed: number 0.1 .. 1000 mm)");
  auto unknown = check_value("alarm", "nope", "1");
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.code(), ConfigError::UnknownKey);
  auto c = build(kGood);
  ASSERT_TRUE(c);
  const auto lines = render_config(*c);
  EXPECT_EQ(lines.size(), schema().size() + 3);  // two points, the one LVDT channel
  EXPECT_EQ(lines[0], "appliance.id = bridge-17");
  EXPECT_EQ(lines[lines.size() - 2], "station.point = CP2 512355.0000 5012340.0000 211.0000");
  EXPECT_EQ(lines.back(), "lvdt.channel = LVDT1 address=1 function=3 register=2 type=float32 word_order=lsw_first "
                          "scale=0.5 offset=0 status_register=yes");
}

TEST(Config, ShippedBoardFilesAreValid) {
  const std::filesystem::path root = RGBDMON_SOURCE_DIR "/board";
  for (const char* b : {"sim", "rpi4", "bbb"}) {
    const std::filesystem::path files[] = {root / b / "board.conf", root / b / "rgbdmon.conf"};
    auto c = load_config(files);
    EXPECT_TRUE(c) << b << ": " << c.message();
  }
  auto missing = load_config(std::vector<std::filesystem::path>{"/nonexistent/x.conf"});
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.code(), ConfigError::Unreadable);
  EXPECT_NE(missing.message().find("/nonexistent/x.conf"), std::string::npos);
}

TEST(Config, CycleTimeoutsAreKeysWithDefaultsAndRanges) {
  auto d = build(kGood);
  ASSERT_TRUE(d) << d.message();
  EXPECT_EQ(d->cycle.wake_ms, 5000);
  EXPECT_EQ(d->cycle.power_up_ms, 200);
  EXPECT_EQ(d->cycle.instrument_ms, 10000);
  EXPECT_EQ(d->cycle.station_check_ms, 30000);
  EXPECT_EQ(d->cycle.image_ms, 30000);
  EXPECT_EQ(d->cycle.scan_ms, 120000);
  EXPECT_EQ(d->cycle.lvdt_ms, 500);
  EXPECT_EQ(d->cycle.processing_ms, 300000);
  EXPECT_EQ(d->cycle.persist_ms, 30000);
  EXPECT_EQ(d->cycle.uplink_ms, 10000);
  EXPECT_EQ(d->instrument.import_dir, "/var/lib/rgbdmon/import");
  auto c = build(std::string(kGood) + "[cycle]\nwake_ms = 100\npower_up_ms = 25000\ninstrument_ms = 60000\n"
                 "station_check_ms = 120000\nimage_ms = 20000\nscan_ms = 900000\nlvdt_ms = 300\n"
                 "processing_ms = 600000\npersist_ms = 1000\nuplink_ms = 20000\n");
  ASSERT_TRUE(c) << c.message();
  EXPECT_EQ(c->cycle.wake_ms, 100);
  EXPECT_EQ(c->cycle.power_up_ms, 25000);
  EXPECT_EQ(c->cycle.scan_ms, 900000);
  EXPECT_EQ(c->cycle.uplink_ms, 20000);
  const struct {
    const char* line;
    const char* expect;
  } bad[] = {
      {"scan_ms = 0", "[cycle] scan_ms = '0': out of range (allowed: integer 100 .. 7200000 ms)"},
      {"lvdt_ms = 1e3", "[cycle] lvdt_ms = '1e3': not an integer"},
      {"processing_ms = 999", "[cycle] processing_ms = '999': out of range (allowed: integer 1000 .. 3600000 ms)"},
      {"power_up_ms = -1", "[cycle] power_up_ms = '-1': out of range"},
  };
  for (const auto& b : bad) {
    auto r = build(std::string(kGood) + "[cycle]\n" + b.line + "\n");
    ASSERT_FALSE(r) << b.line;
    EXPECT_NE(r.message().find(b.expect), std::string::npos) << r.message();
  }
  auto typo = build(std::string(kGood) + "[cycle]\nscan_s = 10\n");
  ASSERT_FALSE(typo);
  EXPECT_NE(typo.message().find("unknown key [cycle] scan_s"), std::string::npos) << typo.message();
}

TEST(Config, LvdtFramingAndChannelsWithTheKeysAsDefaults) {
  auto one = build(kGood);
  ASSERT_TRUE(one) << one.message();
  EXPECT_EQ(one->lvdt.framing, "8E1");  // Modbus RTU's default
  ASSERT_EQ(one->lvdt.channels.size(), 1u);  // no channel lines: LVDT1 of the [lvdt] keys
  EXPECT_EQ(one->lvdt.channels[0].id, "LVDT1");
  EXPECT_EQ(one->lvdt.channels[0].reg, 2);
  EXPECT_EQ(one->lvdt.channels[0].word_order, "lsw_first");
  EXPECT_EQ(one->lvdt.channels[0].type, "float32");

  std::string text = with(kGood, "scale = 0.5", "scale = 0.5\nframing = 8N2\ntype = int16\n"
                          "channel = WEST address=1 register=0\n"
                          "channel = MID address=2 function=4 type=int32 word_order=msw_first scale=0.0001 offset=-5\n"
                          "channel = EAST address=3 register=10 type=uint16 status_register=no");
  auto c = build(text);
  ASSERT_TRUE(c) << c.message();
  EXPECT_EQ(c->lvdt.framing, "8N2");
  ASSERT_EQ(c->lvdt.channels.size(), 3u);
  const auto& w = c->lvdt.channels[0];
  EXPECT_EQ(w.id, "WEST");
  EXPECT_EQ(w.type, "int16");  // the [lvdt] type
  EXPECT_EQ(w.scale, 0.5);
  EXPECT_EQ(w.word_order, "lsw_first");
  const auto& m = c->lvdt.channels[1];
  EXPECT_EQ(m.address, 2);
  EXPECT_EQ(m.function, 4);
  EXPECT_EQ(m.reg, 2);
  EXPECT_EQ(m.type, "int32");
  EXPECT_EQ(m.word_order, "msw_first");
  EXPECT_EQ(m.scale, 0.0001);
  EXPECT_EQ(m.offset, -5);
  EXPECT_EQ(c->lvdt.channels[2].status_register, "no");
  EXPECT_EQ(c->lvdt.channels[2].type, "uint16");
}

TEST(Config, LvdtChannelErrorsNameTheLineAndTheKey) {
  std::string eight;
  for (int i = 1; i <= 8; ++i) eight += "channel = L" + std::to_string(i) + " address=" + std::to_string(i) + "\n";
  const std::string base = with(kGood, "scale = 0.5", "scale = 0.5\n" + eight);
  auto ok = build(base);
  ASSERT_TRUE(ok) << ok.message();
  EXPECT_EQ(ok->lvdt.channels.size(), 8u);
  const size_t lvdt_line = 33;  // "scale = 0.5" in kGood; the channel lines follow it
  const struct {
    std::string line;
    ConfigError code;
    std::string says;
  } cases[] = {
      {"channel = L9 address=9", ConfigError::OutOfRange,
       "site.conf:" + std::to_string(lvdt_line + 9) + ": [lvdt] channel = 'L9 address=9': more than 8 channels"},
      {"channel = X type=int8", ConfigError::OutOfRange,
       "[lvdt] channel = 'X type=int8': [lvdt] type = 'int8': not a known choice (allowed: one of "
       "int16|uint16|int32|float32)"},
      {"channel = X address=300", ConfigError::OutOfRange, "[lvdt] address = '300': out of range"},
      {"channel = X function=6", ConfigError::OutOfRange, "[lvdt] function = '6': out of range"},
      {"channel = X gain=2", ConfigError::UnknownKey, "[lvdt] channel = 'X gain=2': unknown channel key 'gain'"},
      {"channel = X scale", ConfigError::UnknownKey, "unknown channel key 'scale'"},
      {"channel = L1", ConfigError::BadValue, "duplicate channel id L1"},
      {"channel = ", ConfigError::BadValue, "no channel id"},
      {"channel = address=2", ConfigError::BadValue, "'address=2' is not a channel id"},
      {"channel = ABCDEFGHIJKLMNOP", ConfigError::BadValue, "is not a channel id"},
  };
  for (const auto& k : cases) {
    // the bad line replaces the 8th channel, except the 9th-channel case, which adds one
    const std::string text = k.code == ConfigError::OutOfRange && k.line.find("L9") != std::string::npos
                                 ? with(base, "channel = L8", "channel = L8 address=8\n" + k.line)
                                 : with(base, "channel = L8", k.line);
    auto r = build(text);
    ASSERT_FALSE(r) << k.line;
    EXPECT_EQ(r.code(), k.code) << r.message();
    EXPECT_NE(r.message().find(k.says), std::string::npos) << r.message();
    EXPECT_NE(r.message().find("site.conf:"), std::string::npos) << r.message();
  }
  auto framing = build(with(kGood, "scale = 0.5", "scale = 0.5\nframing = 8E2"));
  ASSERT_FALSE(framing);
  EXPECT_NE(framing.message().find("[lvdt] framing = '8E2': not a known choice (allowed: one of 8N1|8E1|8O1|8N2)"),
            std::string::npos)
      << framing.message();
}
