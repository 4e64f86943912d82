// hal/camera without a camera (no /dev/video* on the host): the frame conversions on
// synthetic GREY, YUYV and MJPEG buffers, and V4l2Camera's errors for a missing device and
// for files that are not V4L2 devices (VIDIOC_QUERYCAP answers ENOTTY). Not tested: the
// streaming path (S_FMT, REQBUFS, mmap, QBUF/DQBUF, STREAMON/OFF) against a real driver.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "hal/camera/frame_convert.hpp"
#include "hal/camera/v4l2_camera.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using hal::camera::convert_frame;
using hal::camera::Frame;
using hal::camera::PixelFormat;
using hal::camera::V4l2Camera;
using hal::device::DeviceError;

// A YUYV frame (Y0 U Y1 V per pixel pair) whose luma is 60 + 10 r + x, with `pad` bytes after each line.
std::vector<std::uint8_t> yuyv(int w, int h, int pad, int u, int v) {
  std::vector<std::uint8_t> b(size_t((2 * w + pad) * h), 0xEE);
  for (int r = 0; r < h; ++r)
    for (int x = 0; x < w; x += 2) {
      std::uint8_t* p = &b[size_t(r * (2 * w + pad) + 2 * x)];
      p[0] = std::uint8_t(60 + 10 * r + x);
      p[1] = std::uint8_t(u);
      p[2] = std::uint8_t(60 + 10 * r + x + 1);
      p[3] = std::uint8_t(v);
    }
  return b;
}

TEST(FrameConvert, YuyvToGreyTakesTheLumaOverPaddedLines) {
  const int w = 6, h = 3, pad = 4;
  auto b = yuyv(w, h, pad, 90, 200);
  cv::Mat out(h, w, CV_8UC1);
  const uchar* reserved = out.data;
  auto st = convert_frame({b.data(), b.size(), w, h, size_t(2 * w + pad), PixelFormat::Yuyv}, out);
  ASSERT_TRUE(st) << st.message();
  EXPECT_EQ(out.data, reserved);  // the caller's buffer, no reallocation
  for (int r = 0; r < h; ++r)
    for (int x = 0; x < w; ++x) EXPECT_EQ(out.at<uchar>(r, x), 60 + 10 * r + x) << r << "," << x;
}

TEST(FrameConvert, YuyvNeutralChromaToBgrIsGrey) {
  const int w = 4, h = 2;
  auto b = yuyv(w, h, 0, 128, 128);
  cv::Mat out(h, w, CV_8UC3);
  ASSERT_TRUE(convert_frame({b.data(), b.size(), w, h, 0, PixelFormat::Yuyv}, out));
  for (int r = 0; r < h; ++r)
    for (int x = 0; x < w; ++x) {
      const auto px = out.at<cv::Vec3b>(r, x);
      const int y = 60 + 10 * r + x;  // BT.601 video range: (Y - 16) * 255 / 219
      const int expect = int(std::lround((y - 16) * 255.0 / 219.0));
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(px[c], expect, 2) << r << "," << x << " channel " << c;
    }
}

TEST(FrameConvert, YuyvRedChromaMakesRedDominate) {
  const int w = 2, h = 1;
  std::vector<std::uint8_t> b = {120, 90, 120, 230};  // low U, high V: red
  cv::Mat out(h, w, CV_8UC3);
  ASSERT_TRUE(convert_frame({b.data(), b.size(), w, h, 0, PixelFormat::Yuyv}, out));
  const auto px = out.at<cv::Vec3b>(0, 0);  // B G R
  EXPECT_GT(px[2], px[1] + 60);
  EXPECT_GT(px[2], px[0] + 60);
}

TEST(FrameConvert, GreyCopiesAndExpands) {
  const int w = 5, h = 2, stride = 8;
  std::vector<std::uint8_t> b(stride * h, 0);
  for (int r = 0; r < h; ++r)
    for (int x = 0; x < w; ++x) b[size_t(r * stride + x)] = std::uint8_t(40 * r + 7 * x);
  cv::Mat grey, bgr(h, w, CV_8UC3);
  ASSERT_TRUE(convert_frame({b.data(), b.size(), w, h, stride, PixelFormat::Grey}, grey));  // empty: created grey
  ASSERT_EQ(grey.type(), CV_8UC1);
  ASSERT_TRUE(convert_frame({b.data(), b.size(), w, h, stride, PixelFormat::Grey}, bgr));
  for (int r = 0; r < h; ++r)
    for (int x = 0; x < w; ++x) {
      EXPECT_EQ(grey.at<uchar>(r, x), 40 * r + 7 * x);
      EXPECT_EQ(bgr.at<cv::Vec3b>(r, x), cv::Vec3b::all(uchar(40 * r + 7 * x)));
    }
}

TEST(FrameConvert, MjpegDecodesAtTheConfiguredSize) {
  cv::Mat img(48, 64, CV_8UC1);
  for (int r = 0; r < img.rows; ++r)
    for (int x = 0; x < img.cols; ++x) img.at<uchar>(r, x) = uchar(2 * x + r);
  std::vector<uchar> jpg;
  ASSERT_TRUE(cv::imencode(".jpg", img, jpg, {cv::IMWRITE_JPEG_QUALITY, 95}));
  cv::Mat out(48, 64, CV_8UC1);
  auto st = convert_frame({jpg.data(), jpg.size(), 64, 48, 0, PixelFormat::Mjpeg}, out);
  ASSERT_TRUE(st) << st.message();
  double maxdiff = 0;
  cv::minMaxLoc(cv::abs(out - img), nullptr, &maxdiff);
  EXPECT_LE(maxdiff, 8);
  cv::Mat other(40, 64, CV_8UC1);
  auto wrong = convert_frame({jpg.data(), jpg.size(), 64, 40, 0, PixelFormat::Mjpeg}, other);
  ASSERT_FALSE(wrong);
  EXPECT_NE(wrong.message().find("decodes to 64x48, expected 64x40"), std::string::npos) << wrong.message();
  std::vector<uchar> junk(100, 0x55);
  auto bad = convert_frame({junk.data(), junk.size(), 64, 48, 0, PixelFormat::Mjpeg}, out);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.message().find("MJPG frame of 100 bytes does not decode"), std::string::npos) << bad.message();
}

TEST(FrameConvert, ShortFramesAndWrongOutputsAreErrors) {
  std::vector<std::uint8_t> b(2 * 4 * 3 - 1, 0);
  cv::Mat out(3, 4, CV_8UC1);
  auto st = convert_frame({b.data(), b.size(), 4, 3, 0, PixelFormat::Yuyv}, out);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.code(), DeviceError::Io);
  EXPECT_NE(st.message().find("YUYV frame of 23 bytes, 4x3 needs 24"), std::string::npos) << st.message();
  std::vector<std::uint8_t> ok(24, 0);
  cv::Mat small(2, 4, CV_8UC1), wrong_type(3, 4, CV_16UC1);
  EXPECT_EQ(convert_frame({ok.data(), ok.size(), 4, 3, 0, PixelFormat::Yuyv}, small).code(), DeviceError::BadConfig);
  EXPECT_EQ(convert_frame({ok.data(), ok.size(), 4, 3, 0, PixelFormat::Yuyv}, wrong_type).code(), DeviceError::BadConfig);
  EXPECT_EQ(convert_frame({ok.data(), ok.size(), 4, 3, 5, PixelFormat::Yuyv}, out).code(), DeviceError::Io);  // stride < row
}

TEST(V4l2Camera, MissingDeviceIsNamed) {
  rgbdmon_test::TempDir tmp;
  V4l2Camera cam({.path = tmp.file("video0")});
  auto st = cam.open();
  ASSERT_FALSE(st);
  EXPECT_EQ(st.code(), DeviceError::NotFound);
  EXPECT_NE(st.message().find("camera " + tmp.file("video0") + ": open"), std::string::npos) << st.message();
  cv::Mat out;
  auto c = cam.capture(out);
  ASSERT_FALSE(c);
  EXPECT_EQ(c.code(), DeviceError::Closed);
}

TEST(V4l2Camera, FilesThatAreNotV4l2DevicesFailAtQuerycap) {
  rgbdmon_test::TempDir tmp;
  std::ofstream(tmp.file("video0")).close();
  for (const std::string& path : {std::string("/dev/null"), tmp.file("video0")}) {
    V4l2Camera cam({.path = path});
    auto st = cam.open();
    ASSERT_FALSE(st) << path;
    EXPECT_NE(st.message().find("camera " + path + ": VIDIOC_QUERYCAP: "), std::string::npos) << st.message();
    EXPECT_NE(st.message().find("not a V4L2 capture device"), std::string::npos) << st.message();
  }
}

TEST(V4l2Camera, BufferCountIsChecked) {
  V4l2Camera cam({.path = "/dev/null", .buffers = 9});
  auto st = cam.open();
  ASSERT_FALSE(st);
  EXPECT_EQ(st.code(), DeviceError::BadConfig);
  EXPECT_NE(st.message().find("9 buffers (allowed 1 .. 8)"), std::string::npos) << st.message();
}

}  // namespace
