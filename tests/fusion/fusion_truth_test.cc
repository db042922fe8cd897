// Fused hints of the synthetic sequence against its known disparity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "fusion/fusion.h"
#include "image/pillow_resize.h"
#include "stereo/sgbm_sweep.h"
#include "synthetic/synthetic_sequence.h"

namespace depth_hints {
namespace {

// How well a disparity map (raw SGBM units at hint size) matches the truth where `region`.
struct Agreement {
  double coverage = 0;    // share of region pixels with a disparity
  double within_1px = 0;  // share of region pixels with a disparity within 1 px of the truth
  double over_3px = 0;    // share of region pixels whose disparity is > 3 px off
};

Agreement Compare(const cv::Mat& raw, const cv::Mat& truth, const cv::Mat& region) {
  double pixels = 0, valid = 0, close = 0, far = 0;
  for (int y = 0; y < raw.rows; ++y) {
    for (int x = 0; x < raw.cols; ++x) {
      if (!region.at<uint8_t>(y, x)) continue;
      ++pixels;
      const int16_t d = raw.at<int16_t>(y, x);
      if (d <= 0) continue;
      ++valid;
      const double error = std::abs(d / 16.0 - truth.at<float>(y, x));
      close += error <= 1.0;
      far += error > 3.0;
    }
  }
  return {valid / pixels, close / pixels, far / pixels};
}

TEST(FusionTruth, SyntheticHintsAreAccurateAndRecoverThinPoles) {
  const cv::Size hint_size(1024, 320);
  SyntheticSequenceOptions options;
  options.num_frames = 12;
  const SweepMatcher matcher(SweepConfig::Reference());
  const HintCamera camera = HintCamera::Reference(hint_size.width, hint_size.height);
  for (int frame : {3, 9}) {
    const SyntheticFrame rendered = RenderSyntheticFrame(options, frame);
    cv::Mat left, right;
    cv::cvtColor(rendered.left.image, left, cv::COLOR_BGR2RGB);
    cv::cvtColor(rendered.right.image, right, cv::COLOR_BGR2RGB);
    left = PillowLanczosResize(left, hint_size);
    right = PillowLanczosResize(right, hint_size);
    cv::Mat truth, thin;
    cv::resize(rendered.left.disparity * (double(hint_size.width) / options.width), truth,
               hint_size, 0, 0, cv::INTER_NEAREST);
    cv::resize(rendered.left.thin_mask, thin, hint_size, 0, 0, cv::INTER_NEAREST);
    const cv::Mat everywhere(hint_size, CV_8U, cv::Scalar(255));

    const std::vector<cv::Mat> runs = matcher.MatchAll(left, right, Side::kLeft);
    std::vector<FusionCandidate> candidates;
    for (size_t run = 0; run < runs.size(); ++run) {
      candidates.push_back({runs[run], static_cast<uint8_t>(matcher.plan().setting_of_run[run])});
    }
    FusionInputs inputs{left, right, Side::kLeft, camera, camera.InverseIntrinsics(), {}};
    const FusedHint hint = FuseCandidates(inputs, candidates);

    const Agreement fused = Compare(hint.disparity, truth, everywhere);
    const Agreement fused_thin = Compare(hint.disparity, truth, thin);
    std::printf(
        "frame %d fused: coverage %.3f within 1px %.3f over 3px %.3f; thin within 1px %.3f\n",
        frame, fused.coverage, fused.within_1px, fused.over_3px, fused_thin.within_1px);
    EXPECT_GT(fused.coverage, 0.85);
    EXPECT_GT(fused.within_1px, 0.80);
    EXPECT_LT(fused.over_3px, 0.05);

    double worst_thin = 1.0, best_thin = 0.0;
    for (size_t run = 0; run < runs.size(); ++run) {
      const Agreement single_thin = Compare(runs[run], truth, thin);
      std::printf("  setting %d alone: thin within 1px %.3f, coverage %.3f\n",
                  matcher.plan().setting_of_run[run], single_thin.within_1px, single_thin.coverage);
      worst_thin = std::min(worst_thin, single_thin.within_1px);
      best_thin = std::max(best_thin, single_thin.within_1px);
    }
    // On thin structures the fusion beats every setting alone, the worst by far.
    EXPECT_GT(fused_thin.within_1px, best_thin);
    EXPECT_GT(fused_thin.within_1px, worst_thin + 0.1);
  }
}

}  // namespace
}  // namespace depth_hints
