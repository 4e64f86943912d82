#include "core/report/displacement_table.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

#include "core/common/strings.hpp"

namespace core::report {

const char* displacement_csv_header() {
  return "id,ref_u,ref_v,cur_u,cur_v,ref_x,ref_y,ref_h,cur_x,cur_y,cur_h,dx_mm,dy_mm,dh_mm,d3d_mm,"
         "sigma_dh_mm,d2d_mm,sigma_dx_mm,sigma_dy_mm,chi2,p_value,significant,zncc,ref_support,cur_support";
}

ReportStatus write_displacements_csv(const std::filesystem::path& file, const pipeline::EpochResult& r) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(file.c_str(), "w"), &std::fclose);
  if (!f) return fail(ReportError::Write, strprintf("cannot write %s", file.c_str()));
  std::fprintf(f.get(), "%s\n", displacement_csv_header());
  // A row in three calls: glibc's printf takes a heap buffer for more than ~20 conversions
  // in one call (the appliance writes this file every epoch and must not allocate).
  for (const auto& p : r.points) {
    std::fprintf(f.get(), "%d,%.4f,%.4f,%.4f,%.4f,%.6f,%.6f,%.6f,", p.id, p.ref_u, p.ref_v, p.cur_u, p.cur_v,
                 p.ref_world.x(), p.ref_world.y(), p.ref_world.z());
    std::fprintf(f.get(), "%.6f,%.6f,%.6f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,", p.cur_world.x(), p.cur_world.y(),
                 p.cur_world.z(), p.d_mm.x(), p.d_mm.y(), p.d_mm.z(), p.d3d_mm, p.sigma_dh_mm, p.d2d_mm);
    std::fprintf(f.get(), "%.4f,%.4f,%.3f,%.3g,%d,%.4f,%d,%d\n", std::sqrt(p.cov_mm2(0, 0)),
                 std::sqrt(p.cov_mm2(1, 1)), p.test.statistic, p.test.p_value, p.test.significant ? 1 : 0, p.zncc,
                 p.ref_support, p.cur_support);
  }
  if (std::fflush(f.get()) != 0 || std::ferror(f.get()))
    return fail(ReportError::Write, strprintf("write error on %s", file.c_str()));
  return {};
}

}  // namespace core::report
