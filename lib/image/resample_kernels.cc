// Compiled once per instruction set: DEPTH_HINTS_RESAMPLE_ISA names the namespace (baseline or
// avx2) and the build adds -mavx2 -mfma for the second copy. Integer arithmetic only (int32
// products and sums that Pillow's own bounds keep from overflowing), so every copy gives the same
// bytes. Like the other kernel files, this one must not instantiate a template or an inline
// function that other files also use (the linker could hand its AVX2 copy to baseline callers):
// plain loops only.
#include "image/resample_kernels.h"

namespace depth_hints::resample_kernels::DEPTH_HINTS_RESAMPLE_ISA {
namespace {

constexpr int32_t kRoundingHalf = 1 << (kPrecisionBits - 1);

// Vectorised across lanes in blocks whose accumulators stay in registers.
void WeightedSum(const uint8_t* __restrict src, ptrdiff_t src_stride,
                 const int32_t* __restrict weights, int taps, int lanes, uint8_t* __restrict out) {
  constexpr int kBlock = 96;
  for (int i0 = 0; i0 < lanes; i0 += kBlock) {
    const int n = lanes - i0 < kBlock ? lanes - i0 : kBlock;
    int32_t acc[kBlock];
    for (int i = 0; i < n; ++i) acc[i] = kRoundingHalf;
    for (int t = 0; t < taps; ++t) {
      const uint8_t* row = src + t * src_stride + i0;
      const int32_t k = weights[t];
      for (int i = 0; i < n; ++i) acc[i] += row[i] * k;
    }
    for (int i = 0; i < n; ++i) {
      const int32_t value = acc[i] >> kPrecisionBits;
      out[i0 + i] = static_cast<uint8_t>(value < 0 ? 0 : (value > 255 ? 255 : value));
    }
  }
}

}  // namespace

const Kernels kKernels = {&WeightedSum};

}  // namespace depth_hints::resample_kernels::DEPTH_HINTS_RESAMPLE_ISA
