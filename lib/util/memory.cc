#include "util/memory.h"

#include <malloc.h>
#include <sys/resource.h>

namespace depth_hints {

double PeakMemoryMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

void ReuseFreedMemory() {
  constexpr int kLargestReusedBlock = 64 << 20;
  mallopt(M_MMAP_THRESHOLD, kLargestReusedBlock);
  mallopt(M_TRIM_THRESHOLD, 4 * kLargestReusedBlock);
}

}  // namespace depth_hints
