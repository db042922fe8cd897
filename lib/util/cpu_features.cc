#include "util/cpu_features.h"

#include <cstdlib>
#include <cstring>

namespace depth_hints {
namespace {

bool ForcedBaseline() {
  const char* isa = std::getenv("DEPTH_HINTS_KERNEL_ISA");
  return isa != nullptr && std::strcmp(isa, "baseline") == 0;
}

}  // namespace

bool UsesAvx2Kernels(KernelIsa isa) {
#if DEPTH_HINTS_HAS_AVX2_KERNELS
  return isa == KernelIsa::kBest && !ForcedBaseline() && __builtin_cpu_supports("avx2") &&
         __builtin_cpu_supports("fma");
#else
  (void)isa;
  (void)ForcedBaseline;
  return false;
#endif
}

const char* BestKernelIsaName() { return UsesAvx2Kernels(KernelIsa::kBest) ? "avx2" : "baseline"; }

}  // namespace depth_hints
