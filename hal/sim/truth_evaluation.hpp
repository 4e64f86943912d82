#pragma once
// Measured displacements against the simulator's truth, for every reported row: the truth
// at the row's reference pixel (SceneTruth: the surface the pixel's true ray meets first,
// its true displacement, its region), the true current pixel from projecting the displaced
// point through the current camera. Residuals = measured - true, scored per region
// (interior / edge / elsewhere, SceneTruth) and over all rows.
#include <span>

#include "core/analysis/summary_stats.hpp"
#include "core/displacement/point_displacement.hpp"
#include "core/geometry/camera.hpp"
#include "hal/sim/scene_truth.hpp"

namespace hal::sim {

// A row is "confidently wrong" when its dh residual exceeds 1 mm and 5 sigma_dh.
inline constexpr double kWrongMm = 1.0;
inline constexpr double kZLimit = 5.0;

struct RegionScore {
  size_t rows = 0;
  size_t flagged = 0;                    // rows with a flag (PointDisplacement::flag)
  size_t flagged_z_over = 0;             // of them with |dh residual| / sigma_dh >= kZLimit
  core::analysis::SummaryStats dh_mm;    // dh residuals
  double max_abs_dh_mm = 0;
  size_t z_over_limit = 0;               // |dh residual| / sigma_dh >= kZLimit
  size_t wrong_over_1mm = 0;             // |dh residual| > kWrongMm
  size_t confident_wrong = 0;            // both
};

struct TruthResiduals {
  size_t points = 0;        // measured points
  size_t on_beam = 0;       // of them in the beam's interior (`margin` inside its edges)
  size_t no_truth = 0;      // rows whose reference pixel's ray meets nothing (none expected)
  // the interior's figures (the precision claims)
  core::analysis::SummaryStats dx_mm, dy_mm, dh_mm;
  double max_abs_dh_mm = 0;
  double max_abs_d_mm = 0;  // largest 3D residual
  core::analysis::SummaryStats px_error;  // |measured cur (u, v) - true cur (u, v)|, px
  core::analysis::SummaryStats dh_z;      // dh residual / sigma_dh: ~N(0, 1) if sigma is honest
  // every row, by region, and all together (the integrity claims)
  RegionScore interior, edge, elsewhere, all;
};

TruthResiduals evaluate_against_truth(const SceneTruth& truth, const core::geometry::Camera& ref_camera,
                                      const core::geometry::Camera& cur_camera,
                                      std::span<const core::displacement::PointDisplacement> points,
                                      int ref_epoch, int cur_epoch, double margin_m = 0.005);

}  // namespace hal::sim
