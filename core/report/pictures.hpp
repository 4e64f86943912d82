#pragma once
// Pictures for people: the image with exaggerated displacement vectors and a scale, and
// histograms (e.g. of residuals against the LVDT or a reference). PNG via OpenCV.
#include <filesystem>
#include <opencv2/core.hpp>
#include <span>
#include <string>

#include "core/pipeline/epoch_result.hpp"
#include "core/report/report_error.hpp"

namespace core::report {

// Vectors (dx, -dh) in the image plane, exaggerated so the longest is ~6 % of the width;
// red = significant, blue = not significant. Written at most `max_width` pixels wide.
ReportStatus write_vector_plot(const std::filesystem::path& file, const cv::Mat& grey,
                               const pipeline::EpochResult& r, int max_width = 1600);
// The same without a path object (what the drawing allocates is OpenCV's).
ReportStatus write_vector_plot(const char* file, const cv::Mat& grey, const pipeline::EpochResult& r,
                               int max_width = 1600);

// A histogram of `values` with `bins` bars, axis labels and n / mean / sd printed.
ReportStatus write_histogram(const std::filesystem::path& file, std::span<const double> values,
                             const std::string& xlabel, int bins = 40);

}  // namespace core::report
