// The arithmetic of the native SGBM sweep (native_sgbm.h): every setting of a sweep matched in
// one pass over an image pair. Compiled twice, for the x86-64 baseline and for AVX2; both give
// the same bits. Only plain pointers and integers cross this interface (see sgbm_kernels.cc).
// Pure functions of their arguments: safe from any thread.
#pragma once

#include <cstddef>
#include <cstdint>

namespace depth_hints::sgbm_kernels {

// The common parameters, already normalised as OpenCV's computeDisparitySGBM does.
struct KernelParams {
  int p1 = 0;
  int p2 = 0;
  int uniqueness_ratio = 0;  // 0..99
  int disp12_max_diff = 1;   // >= 1
  int ftzero = 0;            // max(preFilterCap, 15) | 1, at most 127
};

// The largest half window the kernels take (a block size of 11, the most a sweep may give).
constexpr int kMaxHalfWindow = 5;

// One distinct run: its disparity count (a multiple of 16, below the width minus half_window)
// and half window (at most kMaxHalfWindow); raw receives the disparities before median and speckle
// filtering (width*height int16, rows packed).
struct KernelSetting {
  int num_disparities = 0;
  int half_window = 0;
  int16_t* raw = nullptr;
};

struct KernelInput {
  const uint8_t* left = nullptr;  // 8-bit 3-channel, `step` bytes per row
  const uint8_t* right = nullptr;
  size_t left_step = 0;
  size_t right_step = 0;
  int width = 0;
  int height = 0;
  KernelParams params;
  const KernelSetting* settings = nullptr;
  int num_settings = 0;
};

#define DEPTH_HINTS_SGBM_KERNEL_API                                                     \
  /* int16 elements MatchSettings needs as workspace (it aligns the pointer itself). */ \
  size_t WorkspaceElements(const KernelInput& input);                                   \
  void MatchSettings(const KernelInput& input, int16_t* workspace);

namespace baseline {
DEPTH_HINTS_SGBM_KERNEL_API
}
namespace avx2 {
DEPTH_HINTS_SGBM_KERNEL_API
}

#undef DEPTH_HINTS_SGBM_KERNEL_API

}  // namespace depth_hints::sgbm_kernels
