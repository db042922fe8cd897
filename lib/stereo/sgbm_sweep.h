// Runs the SGM sweep with OpenCV's StereoSGBM or with the native matcher (native_sgbm.h), which
// gives the same bits. Settings that OpenCV treats identically (it uses only block_size / 2 as
// the half window) are matched once and shared.
#pragma once

#include <tbb/enumerable_thread_specific.h>

#include <memory>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dataset/image_id.h"
#include "stereo/native_sgbm.h"
#include "stereo/sweep_config.h"
#include "util/closed_set.h"

namespace depth_hints {

// Which code matches: OpenCV's StereoSGBM, or ours (bit-identical, faster). Runs the native
// matcher cannot reproduce exactly (NativeSweep::Handles) go to OpenCV either way.
enum class MatcherKind { kOpenCv, kNative };
constexpr MatcherKind kDefaultMatcher = MatcherKind::kNative;
// The registry (util/closed_set.h): "opencv", "native".
template <>
const Registry<MatcherKind>& RegistryOf<MatcherKind>();

// Which settings of a sweep share one matcher run.
struct SweepPlan {
  std::vector<int> run_of_setting;  // setting index -> distinct run index
  std::vector<int> setting_of_run;  // run index -> its first (lowest) setting index
};

SweepPlan PlanSweep(const SweepConfig& config);

// Matches rectified 8-bit RGB pairs of equal size. Results are raw disparities (CV_16SC1,
// 1/16 px, < 0 invalid) in the base view of the side; for right-image hints both images are
// flipped, matched with the flipped right image as the left input, and the result flipped
// back. Thread-safe: each thread keeps its own matchers so their buffers are reused.
class SweepMatcher {
 public:
  explicit SweepMatcher(const SweepConfig& config, MatcherKind kind = kDefaultMatcher,
                        KernelIsa isa = KernelIsa::kBest);

  const SweepConfig& config() const { return config_; }
  const SweepPlan& plan() const { return plan_; }
  MatcherKind kind() const { return kind_; }

  // One distinct run of the plan, with OpenCV.
  cv::Mat MatchRun(int run, const cv::Mat& left_rgb, const cv::Mat& right_rgb, Side side) const;
  // All distinct runs, in run order: native ones in one pass, OpenCV ones in parallel.
  std::vector<cv::Mat> MatchAll(const cv::Mat& left_rgb, const cv::Mat& right_rgb, Side side) const;

 private:
  SweepConfig config_;
  SweepPlan plan_;
  MatcherKind kind_;
  std::unique_ptr<NativeSweep> native_;  // when kind_ is kNative
  mutable tbb::enumerable_thread_specific<std::vector<cv::Ptr<cv::StereoSGBM>>> matchers_;
};

}  // namespace depth_hints
