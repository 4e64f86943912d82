#include "core/io/image_file.hpp"

#include <sys/stat.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/opencv_scope.hpp"
#include "core/common/strings.hpp"

namespace core::io {

IoStatus GreyImageReader::read(const std::filesystem::path& file, cv::Mat& out) { return read(file.c_str(), out); }

IoStatus GreyImageReader::read(const char* file, cv::Mat& out) {
  struct stat info {};
  if (::stat(file, &info) != 0 || !S_ISREG(info.st_mode))
    return fail(IoError::NotFound, strprintf("%s: no such image file", file));
  if (auto st = bytes_.open(file); !st) return st;
  if (bytes_.size() == 0) return fail(IoError::Decode, strprintf("%s: image does not decode", file));
  try {
    const OpenCvScope cv_scope;
    const cv::Mat bytes(1, int(bytes_.size()), CV_8U, const_cast<unsigned char*>(bytes_.bytes()));
    cv::imdecode(bytes, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR, &decoded_);
    bytes_.close();
    if (decoded_.empty()) return fail(IoError::Decode, strprintf("%s: image does not decode", file));
    if (decoded_.depth() != CV_8U && decoded_.depth() != CV_16U)
      return fail(IoError::Unsupported, strprintf("%s: only 8- and 16-bit images are supported", file));
    // colour to grey straight into `out` (8-bit) or into grey16_ (16-bit, scaled below)
    cv::Mat& grey = decoded_.depth() == CV_8U ? out : grey16_;
    const cv::Mat* src = &decoded_;
    if (decoded_.channels() == 3 || decoded_.channels() == 4) {
      cv::cvtColor(decoded_, grey, decoded_.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
      src = &grey;
    }
    if (src->depth() == CV_16U)
      src->convertTo(out, CV_8U, 1.0 / 257.0);
    else if (src != &out)
      src->copyTo(out);
  } catch (const cv::Exception& e) {
    bytes_.close();
    return fail(IoError::Decode, strprintf("%s: image does not decode (%s)", file, e.what()));
  }
  return {};
}

IoStatus read_grey_image(const std::filesystem::path& file, cv::Mat& out) {
  GreyImageReader reader;
  return reader.read(file, out);
}

}  // namespace core::io
