#pragma once
// Progress of a long step, for the people watching (the console, rgbdmon run's stderr):
// the step's name, the time since it started and, where the step knows it, the fraction
// done. StepContext::progress() hands it on at most once per progress interval
// (CycleSettings::progress, 1 s) to the owner's sink (EpochCycle::set_progress).
#include <chrono>
#include <cmath>
#include <cstddef>

namespace firmware::cycle {

struct Progress {
  const char* step = "";               // to_string(CycleState)
  std::chrono::milliseconds elapsed{0};  // since the step started
  double fraction = NAN;               // 0..1, NaN = not known
  const char* part = nullptr;          // what the fraction counts within the step ("image", "scan"), or none
};

// "process: 12 s elapsed, 40 % done", "image and scan: 3 s elapsed, image 60 % done"
// ("image and scan: 3 s elapsed" without a fraction) into
// `buf` (no allocation); returns buf. The same words on the console and on stderr.
const char* format_progress(const Progress& p, char* buf, size_t size);

}  // namespace firmware::cycle
