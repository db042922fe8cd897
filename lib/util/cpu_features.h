// Which copy of code compiled once per instruction set runs here: the x86-64 baseline copy or
// the AVX2 + FMA one (DEPTH_HINTS_AVX2_FLAGS in cmake/CompilerOptions.cmake); both give the same
// bits, so the choice changes only the speed.
// The functions read only the CPU and the environment: safe from any thread.
#pragma once

namespace depth_hints {

// kBest: the AVX2 + FMA copy where the CPU has both and the build made it, else the baseline
// copy. The environment variable DEPTH_HINTS_KERNEL_ISA=baseline makes kBest the baseline copy
// too (to compare or test the paths with the same binary).
enum class KernelIsa { kBest, kBaseline };

// Whether `isa` runs the AVX2 + FMA copies on this machine.
bool UsesAvx2Kernels(KernelIsa isa);

// The copies kBest runs on this machine: "avx2" or "baseline".
const char* BestKernelIsaName();

// Of the two copies of a table of kernel functions, the one `isa` runs here; `avx2` is null in
// a build without AVX2 copies (pass DEPTH_HINTS_AVX2_COPY(avx2::kKernels)).
template <typename Kernels>
const Kernels& KernelCopy(KernelIsa isa, const Kernels& baseline, const Kernels* avx2) {
  return avx2 != nullptr && UsesAvx2Kernels(isa) ? *avx2 : baseline;
}
#if DEPTH_HINTS_HAS_AVX2_KERNELS
#define DEPTH_HINTS_AVX2_COPY(table) (&(table))
#else
#define DEPTH_HINTS_AVX2_COPY(table) (nullptr)
#endif

}  // namespace depth_hints
