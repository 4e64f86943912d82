#pragma once
// V4l2Camera: Camera on a Video4Linux2 capture device (/dev/video0: a USB or CSI camera),
// one still frame per capture() by memory-mapped streaming I/O. open() checks
// VIDIOC_QUERYCAP for VIDEO_CAPTURE and STREAMING, sets the configured size and pixel
// format with VIDIOC_S_FMT (a driver that changes either is an error naming what it gave),
// requests and maps the buffers (VIDIOC_REQBUFS, VIDIOC_QUERYBUF, mmap): everything is
// reserved there. capture() queues the buffers, VIDIOC_STREAMON, polls with the timeout,
// VIDIOC_DQBUF (after discard_frames frames: auto exposure settling), converts the frame
// (frame_convert.hpp) and VIDIOC_STREAMOFF. Errors name the device and the ioctl.
#include <chrono>
#include <string>

#include "core/common/bounded_vector.hpp"
#include "hal/camera/camera.hpp"
#include "hal/camera/frame_convert.hpp"

namespace hal::camera {

struct V4l2CameraConfig {
  std::string path = "/dev/video0";
  int width = 1920, height = 1080;
  PixelFormat format = PixelFormat::Yuyv;
  int buffers = 2;  // mmap buffers, 1 .. kMaxBuffers
  int discard_frames = 0;
  std::chrono::milliseconds timeout{2000};  // for each frame
};

class V4l2Camera final : public Camera {
 public:
  static constexpr int kMaxBuffers = 8;
  explicit V4l2Camera(V4l2CameraConfig config) : cfg_(std::move(config)) {}
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;
  ~V4l2Camera() override;

  core::Status<DeviceError> open();
  core::Status<DeviceError> capture(cv::Mat& out) override;
  void close();
  const V4l2CameraConfig& config() const { return cfg_; }

 private:
  struct Buffer {
    void* start = nullptr;
    std::size_t length = 0;
  };
  core::Error<DeviceError> ioctl_error(const char* request) const;
  core::Error<DeviceError> error(DeviceError code, const std::string& what) const;
  core::Status<DeviceError> stream(cv::Mat& out);

  V4l2CameraConfig cfg_;
  int fd_ = -1;
  std::size_t stride_ = 0;  // bytes per line the driver reports
  core::BoundedVector<Buffer> buffers_{kMaxBuffers};
};

}  // namespace hal::camera
