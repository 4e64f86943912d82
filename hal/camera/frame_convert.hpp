#pragma once
// Conversion of one captured frame (V4L2 pixel formats GREY, YUYV, MJPEG) into a grey
// (CV_8UC1) or BGR (CV_8UC3) cv::Mat of the frame's size, without touching a device, so it
// is tested on synthetic buffers. `out` keeps its buffer when it already has the size and
// type (the caller reserves it); an empty Mat is created as CV_8UC1. The one place of
// hal/camera that calls OpenCV: its exceptions are caught here. Errors (a short frame, a
// JPEG that does not decode or has another size) are DeviceError::Io without the device's
// name (the driver puts it in front).
#include <cstddef>
#include <cstdint>
#include <string>

#include <opencv2/core/mat.hpp>

#include "hal/device/device_error.hpp"

namespace hal::camera {

enum class PixelFormat { Grey, Yuyv, Mjpeg };

const char* pixel_format_name(PixelFormat f);  // "GREY", "YUYV", "MJPG" (the V4L2 fourcc)

struct Frame {
  const std::uint8_t* data = nullptr;
  std::size_t bytes = 0;   // bytes used in the buffer
  int width = 0, height = 0;
  std::size_t stride = 0;  // bytes per line (GREY, YUYV); 0 = packed
  PixelFormat format = PixelFormat::Grey;
};

core::Status<device::DeviceError> convert_frame(const Frame& frame, cv::Mat& out);

}  // namespace hal::camera
