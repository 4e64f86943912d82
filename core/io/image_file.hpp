#pragma once
// Reading an epoch's image as 8-bit grey (JPEG, PNG, TIFF; 8-bit grey or colour, 16-bit
// scaled down). The one place where image decoding meets OpenCV.
// GreyImageReader is for a loop over epochs: the file is memory-mapped (no heap buffer)
// and decoded into a kept cv::Mat, so when the size and type repeat neither the decoded
// image nor `out` (preallocated by the caller) is allocated again; what the codec
// allocates inside OpenCV remains (it is counted as OpenCV's, core/common/opencv_scope.hpp).
#include <filesystem>
#include <opencv2/core.hpp>

#include "core/io/io_error.hpp"
#include "core/io/mapped_file.hpp"

namespace core::io {

class GreyImageReader {
 public:
  // Decodes `file` into `out` (CV_8U). A missing file is NotFound, a file that does not
  // decode is Decode; both name the file.
  IoStatus read(const std::filesystem::path& file, cv::Mat& out);
  IoStatus read(const char* file, cv::Mat& out);  // no path object: per epoch

 private:
  MappedFile bytes_;
  cv::Mat decoded_, grey16_;
};

// The same for one image (a reader of its own).
IoStatus read_grey_image(const std::filesystem::path& file, cv::Mat& out);

}  // namespace core::io
