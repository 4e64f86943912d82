#pragma once
// OUT/displacements.csv of `rgbdmon process` (the contract's columns first, then more).
#include <filesystem>

#include "core/pipeline/epoch_result.hpp"
#include "core/report/report_error.hpp"

namespace core::report {

// The header line; the contract's required columns come first, in the contract's order.
const char* displacement_csv_header();

ReportStatus write_displacements_csv(const std::filesystem::path& file, const pipeline::EpochResult& r);
// The same without a path object and without heap allocation (the appliance's per epoch).
ReportStatus write_displacements_csv(const char* file, const pipeline::EpochResult& r);

}  // namespace core::report
