// Our own SGBM sweep: the distinct runs of a sweep matched in one pass per image side, each
// bit-identical to OpenCV 4.6's cv::StereoSGBM::compute in MODE_SGBM (docs/matcher.md).
#pragma once

#include <tbb/enumerable_thread_specific.h>

#include <opencv2/core.hpp>
#include <vector>

#include "dataset/image_id.h"
#include "stereo/sweep_config.h"
#include "util/cpu_features.h"

namespace depth_hints {

class NativeSweep {
 public:
  // run_settings: for each distinct run, the setting whose parameters it uses; `isa` picks the
  // kernels' copy (the same bits on every copy).
  NativeSweep(const SweepConfig& config, std::vector<int> run_settings,
              KernelIsa isa = KernelIsa::kBest);

  // Whether the native arithmetic reproduces OpenCV for this run on images of this size and
  // type: MODE_SGBM parameters whose costs cannot saturate int16 (the reference's do, for block
  // sizes up to 3), minDisparity 0, CV_8UC3, and more columns than the half window right of the
  // disparity range (OpenCV reads uninitialised memory otherwise).
  bool Handles(int run, cv::Size size, int type) const;

  // Fills (*runs)[run] (CV_16SC1 raw disparities as compute() returns them, in the base view of
  // `side`) for every run it handles; leaves the others untouched. Thread-safe.
  void MatchInto(const cv::Mat& left_rgb, const cv::Mat& right_rgb, Side side,
                 std::vector<cv::Mat>* runs) const;

 private:
  SweepConfig config_;
  std::vector<int> run_settings_;
  KernelIsa isa_;
  mutable tbb::enumerable_thread_specific<std::vector<int16_t>> workspaces_;
};

}  // namespace depth_hints
