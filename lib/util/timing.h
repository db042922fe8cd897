// Elapsed time on the steady clock, for the timings jobs report.
// Reentrant.
#pragma once

#include <chrono>

namespace depth_hints {

// Seconds from `start` (a std::chrono::steady_clock::now()) to now.
inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace depth_hints
