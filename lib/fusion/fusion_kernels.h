// The fusion's per-row arithmetic (fusion.h): the image as floats, base statistics, warp, DSSIM +
// L1 loss, argmin. Compiled twice, for the x86-64 baseline and for AVX2 + FMA; both copies give the
// same bits. Only plain pointers and numbers cross this interface (see fusion_kernels.cc).
// Pure functions of their arguments: safe from any thread.
#pragma once

#include <cstddef>
#include <cstdint>

#include "util/cpu_features.h"

namespace depth_hints::fusion_kernels {

// Three float planes of width x height with a one-pixel border: pixel (x, y) of plane c is
// origin[c][y * stride + x] for x in [-1, width], y in [-1, height].
// Plain structs (no member initialisers, so no constructor is compiled with the AVX2 copy).
struct Planes {
  const float* origin[3];
  ptrdiff_t stride;
};

// The reference's backproject -> project -> normalise of one view pair.
struct WarpGeometry {
  int width;
  int height;
  float depth_numerator;  // fx * baseline
  float projection[12];   // row-major 3x4 P = (K T)[:3]
};

struct Kernels {
  // Row of an 8-bit RGB image as three float planes of value / 255 (ToTensor).
  void (*unit_row)(const uint8_t* rgb, int width, float* const out[3]);
  // Row y of the base image's 3x3 mean and variance box(y*y) - mean^2 (reflect-101 border
  // already in `base`), per channel.
  void (*base_statistics_row)(const Planes& base, int y, int width, float* const mean[3],
                              float* const variance[3]);
  // Row y of the lookup image warped with `raw` (CV_16S disparities, 1/16 px, <= 0 = depth 0)
  // by grid_sample(bilinear, border, align_corners=True), into out[c][x]; with a non-null
  // `previous_raw`, `out` holds its warp and only blocks where raw differs are warped again.
  // ray_* are the pixel rays invK [x, y, 1]; sample_x and sample_y scratch of `width` floats.
  void (*warp_row)(const WarpGeometry& geometry, const Planes& lookup, const int16_t* raw,
                   const int16_t* previous_raw, const float* ray_x, const float* ray_y,
                   const float* ray_z, float* sample_x, float* sample_y, float* const out[3]);
  // loss[x] = 0.85 * mean_c clamp((1 - SSIM_c) / 2, 0, 1) + 0.15 * mean_c |base_c - warped_c|
  // for x in [begin, end) of row y; mean and variance are row y of the base statistics, scratch
  // holds 6 * width floats.
  void (*loss_row)(const Planes& warped, const Planes& base, const float* const mean[3],
                   const float* const variance[3], int y, int begin, int end, int width,
                   float* scratch, float* loss);
  // The argmin step of one candidate over [begin, end): where it may win (any pixel when holes
  // compete, else where raw > 0) and loss < best, best = loss and index = candidate. With a
  // non-null `winner`, first the runner-up: other = the lowest loss of a candidate whose raw
  // disparity (holes as 0) differs from the winner's (winner starts at INT16_MIN, other at +inf).
  // With a non-null `hole`, hole = the lower of it and the loss where raw <= 0.
  void (*score_row)(const int16_t* raw, const float* loss, int begin, int end, bool holes_compete,
                    uint8_t candidate, float* best, uint8_t* index, int16_t* winner, float* other,
                    float* hole);
  // Row of the hint from the argmin's winners: where candidate index[x] (< candidates) has a
  // disparity > 0 in its row rows[index[x]], disparity[x] = it and setting[x] =
  // settings[index[x]]; elsewhere `no_hint_setting` and a disparity of `zero_disparity_hole` where
  // the winner's is exactly 0, else 0 (also where index[x] >= candidates). Returns how many
  // pixels have a hint.
  int (*hint_row)(const int16_t* const* rows, const uint8_t* settings, int candidates,
                  const uint8_t* index, int width, uint8_t no_hint_setting,
                  int16_t zero_disparity_hole, int16_t* disparity, uint8_t* setting);
  // agreement[x] += 1 where `candidate` has a disparity (> 0) within 1 px of `disparity`'s (> 0).
  void (*agreement_row)(const int16_t* candidate, const int16_t* disparity, int width,
                        uint8_t* agreement);
};

namespace baseline {
extern const Kernels kKernels;
}
namespace avx2 {
extern const Kernels kKernels;
}

// The copy `isa` runs on this machine (defined in fusion.cc).
const Kernels& KernelsFor(KernelIsa isa);

}  // namespace depth_hints::fusion_kernels
