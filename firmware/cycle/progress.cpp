#include "firmware/cycle/progress.hpp"

#include <cstdio>

namespace firmware::cycle {

const char* format_progress(const Progress& p, char* buf, size_t size) {
  const double s = double(p.elapsed.count()) / 1000.0;
  if (std::isnan(p.fraction)) std::snprintf(buf, size, "%s: %.0f s elapsed", p.step, s);
  else
    std::snprintf(buf, size, "%s: %.0f s elapsed, %s%s%.0f %% done", p.step, s, p.part ? p.part : "", p.part ? " " : "",
                  std::floor(100.0 * p.fraction));
  return buf;
}

}  // namespace firmware::cycle
