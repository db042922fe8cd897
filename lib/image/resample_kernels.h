// The inner sum of the Lanczos resize (pillow_resize.cc), compiled once per instruction set
// (baseline, AVX2): plain integer loops, so both copies give the same bytes.
// Pure functions of their arguments: safe from any thread.
#pragma once

#include <cstddef>
#include <cstdint>

#include "util/cpu_features.h"

namespace depth_hints::resample_kernels {

// Pillow's fixed point: 32 bits less 8 for the value and 2 for overshoot.
constexpr int kPrecisionBits = 32 - 8 - 2;

struct Kernels {
  // out[i] = clip((2^(kPrecisionBits - 1) + sum over t < taps of src[t * src_stride + i] *
  // weights[t]) >> kPrecisionBits, 0, 255) for i < lanes.
  void (*weighted_sum)(const uint8_t* src, ptrdiff_t src_stride, const int32_t* weights, int taps,
                       int lanes, uint8_t* out);
};

namespace baseline {
extern const Kernels kKernels;
}
namespace avx2 {
extern const Kernels kKernels;
}

// The copy `isa` runs on this machine (defined in pillow_resize.cc).
const Kernels& KernelsFor(KernelIsa isa);

}  // namespace depth_hints::resample_kernels
