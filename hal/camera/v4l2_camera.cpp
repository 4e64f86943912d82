#include "hal/camera/v4l2_camera.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>

#include "core/common/strings.hpp"

namespace hal::camera {

using core::fail;
using core::strprintf;

namespace {

int xioctl(int fd, unsigned long request, void* arg) {
  int r;
  do r = ::ioctl(fd, request, arg);
  while (r < 0 && errno == EINTR);
  return r;
}

std::uint32_t fourcc(PixelFormat f) {
  switch (f) {
    case PixelFormat::Grey: return V4L2_PIX_FMT_GREY;
    case PixelFormat::Yuyv: return V4L2_PIX_FMT_YUYV;
    case PixelFormat::Mjpeg: return V4L2_PIX_FMT_MJPEG;
  }
  return 0;
}

std::string fourcc_text(std::uint32_t f) {
  return {char(f & 0xff), char((f >> 8) & 0xff), char((f >> 16) & 0xff), char((f >> 24) & 0xff)};
}

}  // namespace

V4l2Camera::~V4l2Camera() { close(); }

core::Error<DeviceError> V4l2Camera::ioctl_error(const char* request) const {
  const int err = errno;
  auto e = device::errno_error(err, "camera " + cfg_.path, request);
  if (device::is_no_such_ioctl(err) || err == EINVAL) e.message += " (not a V4L2 capture device?)";
  return e;
}

core::Error<DeviceError> V4l2Camera::error(DeviceError code, const std::string& what) const {
  return fail(code, "camera " + cfg_.path + ": " + what);
}

core::Status<DeviceError> V4l2Camera::open() {
  if (fd_ >= 0) return {};
  if (cfg_.buffers < 1 || cfg_.buffers > kMaxBuffers)
    return error(DeviceError::BadConfig, strprintf("%d buffers (allowed 1 .. %d)", cfg_.buffers, kMaxBuffers));
  fd_ = ::open(cfg_.path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) return device::errno_error(errno, "camera " + cfg_.path, "open");
  const auto failed = [this](core::Error<DeviceError> e) {
    close();
    return e;
  };

  v4l2_capability cap{};
  if (xioctl(fd_, VIDIOC_QUERYCAP, &cap) < 0) return failed(ioctl_error("VIDIOC_QUERYCAP"));
  const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  if (!(caps & V4L2_CAP_VIDEO_CAPTURE) || !(caps & V4L2_CAP_STREAMING))
    return failed(error(DeviceError::BadConfig, strprintf("\"%s\" (%s) cannot capture by streaming I/O (capabilities 0x%08x)",
                                                          reinterpret_cast<const char*>(cap.card),
                                                          reinterpret_cast<const char*>(cap.driver), caps)));

  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = std::uint32_t(cfg_.width);
  fmt.fmt.pix.height = std::uint32_t(cfg_.height);
  fmt.fmt.pix.pixelformat = fourcc(cfg_.format);
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(fd_, VIDIOC_S_FMT, &fmt) < 0) return failed(ioctl_error("VIDIOC_S_FMT"));
  if (fmt.fmt.pix.pixelformat != fourcc(cfg_.format) || int(fmt.fmt.pix.width) != cfg_.width ||
      int(fmt.fmt.pix.height) != cfg_.height)
    return failed(error(DeviceError::BadConfig, strprintf("VIDIOC_S_FMT: asked for %dx%d %s, the driver gives %ux%u %s",
                                                          cfg_.width, cfg_.height, pixel_format_name(cfg_.format),
                                                          fmt.fmt.pix.width, fmt.fmt.pix.height,
                                                          fourcc_text(fmt.fmt.pix.pixelformat).c_str())));
  stride_ = fmt.fmt.pix.bytesperline;

  v4l2_requestbuffers req{};
  req.count = std::uint32_t(cfg_.buffers);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_REQBUFS, &req) < 0) return failed(ioctl_error("VIDIOC_REQBUFS"));
  if (req.count < 1 || req.count > std::uint32_t(kMaxBuffers))
    return failed(error(DeviceError::BadConfig, strprintf("VIDIOC_REQBUFS: the driver gives %u buffers", req.count)));
  for (std::uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (xioctl(fd_, VIDIOC_QUERYBUF, &b) < 0) return failed(ioctl_error("VIDIOC_QUERYBUF"));
    void* p = ::mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
    if (p == MAP_FAILED) return failed(device::errno_error(errno, "camera " + cfg_.path, "mmap"));
    (void)buffers_.try_push({p, b.length});  // count <= kMaxBuffers, checked above
  }
  return {};
}

core::Status<DeviceError> V4l2Camera::capture(cv::Mat& out) {
  if (fd_ < 0) return error(DeviceError::Closed, "capture: not open");
  for (std::uint32_t i = 0; i < buffers_.size(); ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (xioctl(fd_, VIDIOC_QBUF, &b) < 0) return ioctl_error("VIDIOC_QBUF");
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_STREAMON, &type) < 0) return ioctl_error("VIDIOC_STREAMON");
  auto st = stream(out);
  if (xioctl(fd_, VIDIOC_STREAMOFF, &type) < 0 && st) return ioctl_error("VIDIOC_STREAMOFF");  // dequeues all
  return st;
}

// Between STREAMON and STREAMOFF: discard_frames frames, then the one that is converted
// (a frame the driver marks as damaged is skipped, up to kDamagedFrames of them).
core::Status<DeviceError> V4l2Camera::stream(cv::Mat& out) {
  constexpr int kDamagedFrames = 3;
  for (int n = 0, damaged = 0;; ++n) {
    pollfd p{fd_, POLLIN, 0};
    int r;
    do r = ::poll(&p, 1, int(cfg_.timeout.count()));
    while (r < 0 && errno == EINTR);
    if (r < 0) return device::errno_error(errno, "camera " + cfg_.path, "poll");
    if (r == 0) return error(DeviceError::Timeout, strprintf("no frame within %lld ms", (long long)cfg_.timeout.count()));
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_DQBUF, &b) < 0) {
      if (errno == EAGAIN) continue;
      return ioctl_error("VIDIOC_DQBUF");
    }
    if (b.index >= buffers_.size()) return error(DeviceError::Io, strprintf("VIDIOC_DQBUF: buffer %u", b.index));
    if ((b.flags & V4L2_BUF_FLAG_ERROR) && ++damaged > kDamagedFrames)
      return error(DeviceError::Io, strprintf("%d damaged frames (V4L2_BUF_FLAG_ERROR)", damaged));
    if (n < cfg_.discard_frames || (b.flags & V4L2_BUF_FLAG_ERROR)) {
      if (xioctl(fd_, VIDIOC_QBUF, &b) < 0) return ioctl_error("VIDIOC_QBUF");
      continue;
    }
    const Frame f{static_cast<const std::uint8_t*>(buffers_[b.index].start), b.bytesused, cfg_.width, cfg_.height,
                  stride_, cfg_.format};
    if (auto st = convert_frame(f, out); !st) return error(st.code(), st.message());
    return {};
  }
}

void V4l2Camera::close() {
  for (auto& b : buffers_) ::munmap(b.start, b.length);
  buffers_.clear();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace hal::camera
