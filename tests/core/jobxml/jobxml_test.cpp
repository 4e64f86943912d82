// The streaming XML reader (well-formed input in any chunking, malformed input as clear
// errors) and the JobXML mapping: the real Trimble job fixture and a hand-made SX10-like
// export with image, camera and scan records.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/io/jobxml.hpp"
#include "core/io/xml_reader.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using core::io::IoError;

// Records the events as one line of text: <a k=v>text</a>
struct Recorder final : core::io::XmlHandler {
  std::string out;
  bool start_element(std::string_view name, std::span<const core::io::XmlAttribute> attrs) override {
    out += "<" + std::string(name);
    for (const auto& a : attrs) out += " " + std::string(a.name) + "=" + std::string(a.value);
    out += ">";
    return true;
  }
  bool end_element(std::string_view name) override {
    out += "</" + std::string(name) + ">";
    return true;
  }
  bool text(std::string_view chars) override {
    out += chars;
    return true;
  }
};

core::io::IoStatus parse(const std::string& doc, Recorder& rec, size_t chunk = 0) {
  core::io::XmlReader r(rec, "doc.xml");
  if (chunk == 0) {
    if (auto st = r.feed(doc); !st) return st;
  } else {
    for (size_t i = 0; i < doc.size(); i += chunk)
      if (auto st = r.feed(std::string_view(doc).substr(i, chunk)); !st) return st;
  }
  return r.finish();
}

TEST(XmlReader, EventsAreTheSameForAnyChunking) {
  const std::string doc =
      "\xEF\xBB\xBF<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!DOCTYPE JOBFile [ <!ENTITY x \"y\"> ]>\n"
      "<!-- a comment -- with dashes -->\n"
      "<a k='1' m=\"x &amp; &#x3C;y&#62;\"><b/>t&lt;1&gt;&quot;&apos;&#233;<![CDATA[<raw> ]] ]]]>"
      "<c  n = \"2\" ></c ></a>\n";
  Recorder whole;
  ASSERT_TRUE(parse(doc, whole));
  EXPECT_EQ(whole.out, "<a k=1 m=x & <y>><b></b>t<1>\"'\xC3\xA9<raw> ]] ]<c n=2></c></a>");
  for (size_t chunk : {1, 2, 3, 7}) {
    Recorder pieces;
    ASSERT_TRUE(parse(doc, pieces, chunk)) << chunk;
    EXPECT_EQ(pieces.out, whole.out) << chunk;
  }
}

TEST(XmlReader, MalformedInputIsAnErrorNamingTheLineAndElement) {
  struct Case {
    const char* doc;
    const char* expect;  // part of the message
  };
  const Case cases[] = {
      {"<a>\n<b>\n</c></a>", "doc.xml:3:4: end tag </c> does not close <b> (in a/b)"},
      {"<a><b></b>", "ends inside"},
      {"<a/><b/>", "a second root element <b>"},
      {"<a>&nbsp;</a>", "unknown entity &nbsp;"},
      {"<a>&#0;</a>", "bad character reference"},
      {"<a>&#x110000;</a>", "bad character reference"},
      {"<a k=1/>", "not quoted"},
      {"<a k='1' k='2'/>", "repeated"},
      {"<a k ></a>", "without '='"},
      {"x<a/>", "text outside the root element"},
      {"<a></a>junk", "text outside the root element"},
      {"<a><!FOO></a>", "unknown markup"},
      {"< a/>", "not followed by a name"},
      {"<a></ a>", "bad end tag"},
      {"</a>", "without a start tag"},
      {"", "no root element"},
      {"<a k='<'/>", "'<' in an attribute value"},
      {"<a>&amp</a>", "unterminated reference"},
  };
  for (const auto& c : cases) {
    Recorder rec;
    auto st = parse(c.doc, rec);
    ASSERT_FALSE(st) << c.doc;
    EXPECT_EQ(st.code(), IoError::Parse) << c.doc;
    EXPECT_NE(st.message().find(c.expect), std::string::npos) << c.doc << " -> " << st.message();
    EXPECT_EQ(st.message().rfind("doc.xml:", 0), 0u) << st.message();
  }
}

TEST(XmlReader, LimitsHold) {
  std::string deep;
  for (int i = 0; i < 100; ++i) deep += "<a>";
  Recorder rec;
  auto st = parse(deep, rec);
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("nested deeper than 64"), std::string::npos) << st.message();
  const std::string long_name = "<" + std::string(200, 'n') + "/>";
  st = parse(long_name, rec);
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("name longer than"), std::string::npos) << st.message();
  std::string many = "<a";
  for (int i = 0; i < 40; ++i) many += " k" + std::to_string(i) + "='1'";
  st = parse(many + "/>", rec);
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("more than 32 attributes"), std::string::npos) << st.message();
  // a long text run arrives in pieces but whole
  Recorder text;
  ASSERT_TRUE(parse("<a>" + std::string(10000, 'x') + "</a>", text));
  EXPECT_EQ(text.out.size(), 10000u + 7);
}

const fs::path kJobxml = fs::path(RGBDMON_SHARED_DIR) / "fixtures" / "jobxml";

TEST(JobXml, TrimbleSampleJobHasAStationButNoImageOrScan) {
  const fs::path file = kJobxml / "trimble_jxl_sample.jxl";
  if (!fs::exists(file)) GTEST_SKIP() << file << " is absent (the fixtures are in ../shared beside the checkout)";
  auto job = core::io::read_jobxml(file);
  ASSERT_TRUE(job) << job.message();
  EXPECT_EQ(job->job_name, "SAMPLE");
  EXPECT_EQ(job->version, "5.72");
  ASSERT_EQ(job->points.size(), 5u);
  EXPECT_EQ(job->points[0].name, "200");
  EXPECT_DOUBLE_EQ(*job->points[0].north, 374339.865);
  EXPECT_DOUBLE_EQ(*job->points[0].east, 4128109.803);
  EXPECT_DOUBLE_EQ(*job->points[0].elevation, 64.623);
  EXPECT_FALSE(job->points[2].north);  // an observation: ComputedGrid, no Grid
  EXPECT_TRUE(job->points[4].deleted);
  ASSERT_EQ(job->stations.size(), 1u);
  EXPECT_EQ(job->stations[0].id, "0000002b");
  EXPECT_EQ(job->stations[0].name, "200");
  EXPECT_DOUBLE_EQ(job->stations[0].theodolite_height, 1.635);
  EXPECT_TRUE(job->images.empty());
  EXPECT_TRUE(job->scans.empty());
  EXPECT_TRUE(job->cameras.empty());
  auto meta = core::io::jobxml_epoch_meta(*job, kJobxml);
  ASSERT_FALSE(meta);
  EXPECT_EQ(meta.code(), IoError::MissingKey);
  EXPECT_NE(meta.message().find("no ImageRecord (1 StationRecord, 5 PointRecord)"), std::string::npos) << meta.message();
}

TEST(JobXml, SchemaDeclaresTheRecordsTheMappingReads) {
  const fs::path file = kJobxml / "JobXML.xsd";
  if (!fs::exists(file)) GTEST_SKIP() << file << " is absent (the fixtures are in ../shared beside the checkout)";
  // The schema is itself XML: the reader must take all of it (255 kB, deep nesting).
  struct Names final : core::io::XmlHandler {
    std::vector<std::string> elements;
    bool start_element(std::string_view, std::span<const core::io::XmlAttribute> attrs) override {
      for (const auto& a : attrs)
        if (a.name == "name") elements.emplace_back(a.value);
      return true;
    }
    bool end_element(std::string_view) override { return true; }
    bool text(std::string_view) override { return true; }
  } names;
  std::ifstream in(file, std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(in)), {});
  core::io::XmlReader r(names, file.string());
  ASSERT_TRUE(r.feed(all));
  ASSERT_TRUE(r.finish());
  for (const char* e : {"ImageRecord", "CameraRecord", "ScanningRecord", "StationRecord", "BackBearingRecord",
                        "HorizontalAngle", "VerticalAngle", "PixelSizeX", "CK", "X0", "S0", "C0", "Z0",
                        "SourceWidth", "NumberOfPoints", "TheodoliteHeight", "OrientationCorrection"})
    EXPECT_NE(std::find(names.elements.begin(), names.elements.end(), e), names.elements.end()) << e;
}

// A hand-made SX10-like job: station 200 with a back bearing, a camera, an image, a scan.
std::string sx10_job(const std::string& image_file = "images\\IMG_0001.jpg", const std::string& ck = "44.0") {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<JOBFile jobName="BRIDGE" version="5.3" product="Trimble Access">
  <FieldBook>
    <PointRecord ID="00000010" TimeStamp="2026-01-01T10:00:00"><Name>200</Name><Deleted>false</Deleted>
      <Grid><North>5012345.678</North><East>512345.678</East><Elevation>101.250</Elevation></Grid></PointRecord>
    <StationRecord ID="00000011" TimeStamp="2026-01-01T10:01:00"><StationName>200</StationName>
      <TheodoliteHeight>1.500</TheodoliteHeight><StationType>StationSetup</StationType></StationRecord>
    <BackBearingRecord ID="00000012" TimeStamp="2026-01-01T10:02:00"><StationRecordID>00000011</StationRecordID>
      <OrientationCorrection>10.5</OrientationCorrection></BackBearingRecord>
    <CameraRecord ID="00000020" TimeStamp="2026-01-01T10:03:00"><X0>0.0022</X0><Y0>-0.0011</Y0><CK>)" +
         ck + R"(</CK>
      <S0>0.05</S0><C0>0</C0><Z0>-90</Z0><PixelSizeX>0.0022</PixelSizeX><PixelSizeY>0.0022</PixelSizeY>
      <PixelCountX>2592</PixelCountX><PixelCountY>1944</PixelCountY></CameraRecord>
    <ImageRecord ID="00000030" TimeStamp="2026-01-01T10:04:00"><StationID>00000011</StationID>
      <BackBearingID>00000012</BackBearingID><CameraID>00000020</CameraID><FileName>)" +
         image_file + R"(</FileName>
      <HorizontalAngle>355.0</HorizontalAngle><VerticalAngle>91.5</VerticalAngle>
      <Width>1296</Width><Height>972</Height><SourceX>0</SourceX><SourceY>0</SourceY>
      <SourceWidth>2592</SourceWidth><SourceHeight>1944</SourceHeight></ImageRecord>
    <ScanningRecord ID="00000031" TimeStamp="2026-01-01T10:05:00"><StationID>00000011</StationID>
      <Type>ScanRectangle</Type><FileName>scan.pts</FileName><NumberOfPoints>3</NumberOfPoints>
      <HorizontalStep>0.01</HorizontalStep><VerticalStep>0.01</VerticalStep></ScanningRecord>
  </FieldBook>
</JOBFile>
)";
}

void write(const fs::path& f, const std::string& s) {
  fs::create_directories(f.parent_path());
  std::ofstream(f, std::ios::binary) << s;
}

TEST(JobXml, Sx10ExportMapsToAPixelAngleEpoch) {
  rgbdmon_test::TempDir tmp;
  const fs::path dir = tmp.file("epoch-7");
  write(dir / "job.jxl", sx10_job());
  write(dir / "images" / "IMG_0001.jpg", "not decoded here");
  write(dir / "scan.pts", "1\n512345.6 5012355.6 102.7\n");
  core::io::JobXmlParser parser("job.jxl");
  const std::string doc = sx10_job();
  for (size_t i = 0; i < doc.size(); i += 5) ASSERT_TRUE(parser.feed(std::string_view(doc).substr(i, 5)));
  auto job = parser.finish();
  ASSERT_TRUE(job) << job.message();
  auto meta = core::io::jobxml_epoch_meta(*job, dir);
  ASSERT_TRUE(meta) << meta.message();
  EXPECT_EQ(meta->epoch, "epoch-7");
  EXPECT_EQ(meta->time, "2026-01-01T10:04:00");
  EXPECT_DOUBLE_EQ(meta->station.x(), 512345.678);
  EXPECT_DOUBLE_EQ(meta->station.y(), 5012345.678);
  EXPECT_DOUBLE_EQ(meta->station.z(), 101.250 + 1.5);
  EXPECT_EQ(meta->image_file, dir / "images" / "IMG_0001.jpg");
  EXPECT_EQ(meta->scan_file, dir / "scan.pts");
  ASSERT_EQ(meta->camera.model().index(), 1u);
  const auto& p = std::get<1>(meta->camera.model()).params();
  EXPECT_EQ(p.width, 1296);
  EXPECT_EQ(p.height, 972);
  // binned 2x2: pixel angle doubles; the sighting axis is 1 sensor pixel right, 0.5 up
  EXPECT_NEAR(p.pixel_angle, 2 * std::atan(0.0022 / 44.0), 1e-15);
  EXPECT_NEAR(p.cx, (1295.5 + 1.0 + 0.5) / 2 - 0.5, 1e-9);
  EXPECT_NEAR(p.cy, (971.5 - 0.5 + 0.5) / 2 - 0.5, 1e-9);
  EXPECT_NEAR(p.principal_hz, (355.0 + 10.5 - 360.0) * M_PI / 180, 1e-12);  // + orientation correction
  EXPECT_NEAR(p.principal_v, 91.5 * M_PI / 180, 1e-12);
  // 5 cm straight up (V + Z0 = 1.5 deg from the zenith, nearly up)
  EXPECT_NEAR((p.center - meta->station).norm(), 0.05, 1e-8);  // national-grid doubles: ~1e-9 m
  EXPECT_GT(p.center.z() - meta->station.z(), 0.049);
}

TEST(JobXml, BadExportsAreClearErrors) {
  rgbdmon_test::TempDir tmp;
  const fs::path dir = tmp.file("e");
  write(dir / "scan.pts", "1\n0 0 0\n");
  write(dir / "images" / "IMG_0001.jpg", "x");
  auto meta_of = [&](const std::string& doc) -> core::io::IoResult<core::io::EpochMeta> {
    core::io::JobXmlParser parser("job.jxl");
    if (auto st = parser.feed(doc); !st) return st.error();
    auto job = parser.finish();
    if (!job) return job.error();
    return core::io::jobxml_epoch_meta(*job, dir);
  };
  auto r = meta_of(sx10_job("../../etc/passwd"));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.code(), IoError::BadValue);
  EXPECT_NE(r.message().find("not a file inside the export"), std::string::npos) << r.message();
  r = meta_of(sx10_job("missing.jpg"));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.code(), IoError::NotFound);
  EXPECT_NE(r.message().find("missing.jpg"), std::string::npos) << r.message();
  r = meta_of(sx10_job("images/IMG_0001.jpg", "4x4"));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.code(), IoError::BadValue);
  EXPECT_NE(r.message().find("CameraRecord 00000020: <CK> '4x4' is not a number"), std::string::npos) << r.message();
  EXPECT_NE(r.message().find("job.jxl:10:"), std::string::npos) << r.message();
  r = meta_of(sx10_job("images/IMG_0001.jpg", "0"));
  ASSERT_FALSE(r);
  EXPECT_NE(r.message().find("CK, PixelSizeX and PixelSizeY must be > 0"), std::string::npos) << r.message();
  std::string no_scan = sx10_job();
  no_scan.erase(no_scan.find("<ScanningRecord"), no_scan.find("</ScanningRecord>") + 17 - no_scan.find("<ScanningRecord"));
  r = meta_of(no_scan);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.code(), IoError::MissingKey);
  EXPECT_NE(r.message().find("no ScanningRecord from StationRecord 00000011"), std::string::npos) << r.message();
  r = meta_of("<FieldBook/>");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.code(), IoError::Unsupported);
  // truncated in the middle of a record
  const std::string doc = sx10_job();
  r = meta_of(doc.substr(0, doc.find("<ImageRecord") + 70));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.code(), IoError::Parse);
  EXPECT_NE(r.message().find("(in JOBFile/FieldBook/ImageRecord"), std::string::npos) << r.message();
}

}  // namespace
