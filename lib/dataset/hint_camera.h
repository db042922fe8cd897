// The camera model in which hints are expressed: the reference's normalised intrinsics
// (fx = 0.58 W, fy = 1.92 H, cx = 0.5 W, cy = 0.5 H) and a baseline of 0.1, so that
// depth = fx * baseline / disparity is in the reference trainer's units.
// A HintCamera is a plain value: safe to share between threads.
#pragma once

#include <array>
#include <cstdint>

namespace depth_hints {

// SGBM's disparity encoding: int16 with 4 fractional bits (1/16 px).
constexpr int kDisparityScale = 16;

struct HintCamera {
  int width = 0;
  int height = 0;
  float fx = 0.f, fy = 0.f, cx = 0.f,
        cy = 0.f;  // pixels at width x height, float32 as the reference
  float baseline = 0.1f;

  // The reference's camera at a hint resolution of width x height.
  static HintCamera Reference(int width, int height);

  // Depth of a raw SGBM disparity, with the reference's float32 operations and order:
  // (fx * baseline) / (d + 1e-7) * (d > 0). Returns +-0 for raw <= 0 (no hint).
  float DepthFromRawDisparity(int16_t raw_disparity) const;

  // Row-major 3x3 inverse of the intrinsics, each entry the float32 of the exact inverse.
  std::array<float, 9> InverseIntrinsics() const;

  // The inverse the reference warps with: numpy's float32 pinv(K), whose LAPACK-dependent
  // residues are known only for the reference camera at 1024x320 (numpy 1.24, netlib LAPACK:
  // the run of ../shared/reference_hints); for that camera its bits, else the exact inverse.
  std::array<float, 9> WarpInverseIntrinsics() const;
  // Which one WarpInverseIntrinsics gives: "numpy-pinv-1024x320" or "exact".
  const char* WarpInverseIntrinsicsName() const;
};

}  // namespace depth_hints
