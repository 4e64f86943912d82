#pragma once
// OpenCvScope marks, on the current thread, that execution is inside a call into OpenCV.
// Allocation counters (tests/bench/alloc_counter, the cycle's allocation test) use it to
// report OpenCV's internal temporaries apart from the project's own allocations: the
// project's code must not allocate in the per-epoch path, OpenCV's algorithms (ORB's
// pyramids, filter2D's buffers) are measured as a figure.
//
// Put one on the stack right around each OpenCV call of the per-epoch path, inside the
// try block that catches cv::Exception:
//   try { core::OpenCvScope cv_scope; orb->detect(img, kp); } catch (const cv::Exception& e) ...
// It costs a thread-local increment and decrement.

#include "core/common/thread_scope.hpp"

namespace core {

using OpenCvScope = ThreadScope<struct OpenCvTag>;

}  // namespace core
