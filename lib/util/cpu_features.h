// Which copy of code compiled once per instruction set runs here: the x86-64 baseline copy or
// the AVX2 + FMA one (DEPTH_HINTS_AVX2_FLAGS in cmake/CompilerOptions.cmake); both give the same
// bits, so the choice changes only the speed.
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

}  // namespace depth_hints
