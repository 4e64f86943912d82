#pragma once
// Camera: one still frame from a conventional camera (instead of the instrument's telescope
// camera). capture() fills the caller's reserved cv::Mat: CV_8UC1 (grey) or CV_8UC3 (BGR)
// of the camera's configured size; an empty Mat is created at the first capture (warm-up).
// Errors are hal::device::DeviceError naming the device and the operation.
#include <opencv2/core/mat.hpp>

#include "hal/device/device_error.hpp"

namespace hal::camera {

using device::DeviceError;

class Camera {
 public:
  virtual ~Camera() = default;
  virtual core::Status<DeviceError> capture(cv::Mat& out) = 0;
};

}  // namespace hal::camera
