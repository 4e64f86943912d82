#include "hal/camera/frame_convert.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/strings.hpp"

namespace hal::camera {

using core::fail;
using core::strprintf;
using device::DeviceError;

const char* pixel_format_name(PixelFormat f) {
  switch (f) {
    case PixelFormat::Grey: return "GREY";
    case PixelFormat::Yuyv: return "YUYV";
    case PixelFormat::Mjpeg: return "MJPG";
  }
  return "?";
}

namespace {

// The raw frame as a Mat header over the driver's buffer (no copy).
core::Result<cv::Mat, DeviceError> raw_view(const Frame& f, int bytes_per_pixel) {
  const std::size_t row = std::size_t(f.width) * bytes_per_pixel;
  const std::size_t stride = f.stride ? f.stride : row;
  if (stride < row) return fail(DeviceError::Io, strprintf("%s frame: %zu bytes per line, fewer than %d pixels",
                                                           pixel_format_name(f.format), stride, f.width));
  const std::size_t need = stride * std::size_t(f.height - 1) + row;
  if (f.bytes < need)
    return fail(DeviceError::Io, strprintf("%s frame of %zu bytes, %dx%d needs %zu", pixel_format_name(f.format),
                                           f.bytes, f.width, f.height, need));
  return cv::Mat(f.height, f.width, bytes_per_pixel == 1 ? CV_8UC1 : CV_8UC2, const_cast<std::uint8_t*>(f.data),
                 stride);
}

}  // namespace

core::Status<DeviceError> convert_frame(const Frame& f, cv::Mat& out) {
  if (f.width < 1 || f.height < 1 || !f.data)
    return fail(DeviceError::Io, strprintf("%s frame: empty (%dx%d)", pixel_format_name(f.format), f.width, f.height));
  if (out.empty()) out.create(f.height, f.width, CV_8UC1);
  if (out.type() != CV_8UC1 && out.type() != CV_8UC3)
    return fail(DeviceError::BadConfig, "camera output must be CV_8UC1 (grey) or CV_8UC3 (BGR)");
  if (out.rows != f.height || out.cols != f.width)
    return fail(DeviceError::BadConfig, strprintf("camera output is %dx%d, the frame %dx%d", out.cols, out.rows,
                                                  f.width, f.height));
  const bool grey = out.type() == CV_8UC1;
  try {
    switch (f.format) {
      case PixelFormat::Grey: {
        auto raw = raw_view(f, 1);
        if (!raw) return raw.error();
        if (grey) raw->copyTo(out);
        else cv::cvtColor(*raw, out, cv::COLOR_GRAY2BGR);
        return {};
      }
      case PixelFormat::Yuyv: {  // Y0 U Y1 V: the luma is every other byte
        auto raw = raw_view(f, 2);
        if (!raw) return raw.error();
        if (grey) cv::extractChannel(*raw, out, 0);
        else cv::cvtColor(*raw, out, cv::COLOR_YUV2BGR_YUYV);
        return {};
      }
      case PixelFormat::Mjpeg: {
        const cv::Mat bytes(1, int(f.bytes), CV_8UC1, const_cast<std::uint8_t*>(f.data));
        cv::Mat decoded = cv::imdecode(bytes, grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
        if (decoded.empty()) return fail(DeviceError::Io, strprintf("MJPG frame of %zu bytes does not decode", f.bytes));
        if (decoded.rows != f.height || decoded.cols != f.width)
          return fail(DeviceError::Io, strprintf("MJPG frame decodes to %dx%d, expected %dx%d", decoded.cols,
                                                 decoded.rows, f.width, f.height));
        decoded.copyTo(out);
        return {};
      }
    }
  } catch (const cv::Exception& e) {
    return fail(DeviceError::Io, strprintf("%s frame: OpenCV: %s", pixel_format_name(f.format), e.what()));
  }
  return {};
}

}  // namespace hal::camera
