#include "store/hint_consistency.h"

#include <gtest/gtest.h>

#include "fusion/fusion.h"

namespace depth_hints {
namespace {

// A 4x2 hint of the reference sweep: two pixels with a hint, the rest holes.
struct SmallHint {
  cv::Mat disparity = cv::Mat::zeros(2, 4, CV_16SC1);
  cv::Mat setting = cv::Mat(2, 4, CV_8UC1, cv::Scalar(kHoleSetting));
  SmallHint() {
    disparity.at<int16_t>(0, 0) = 5 * 16;
    setting.at<uint8_t>(0, 0) = 0;  // 1x64: below 64 px
    disparity.at<int16_t>(1, 3) = 100 * 16;
    setting.at<uint8_t>(1, 3) = 3;  // 1x160
  }
};

TEST(HintConsistency, AConsistentHintHasNoProblemsAndItsCoverage) {
  SmallHint hint;
  hint.disparity.at<int16_t>(0, 1) = kZeroDisparityHole;  // a hole whose winner found 0
  const HintConsistency result =
      CheckHintConsistency(hint.disparity, hint.setting, SweepConfig::Reference());
  EXPECT_TRUE(result.problems.empty());
  EXPECT_DOUBLE_EQ(result.coverage, 2.0 / 8.0);
}

TEST(HintConsistency, NamesEachKindOfProblemWithItsPixelCount) {
  SmallHint hint;
  hint.disparity.at<int16_t>(0, 1) = -16;  // negative, and not kZeroDisparityHole
  hint.setting.at<uint8_t>(0, 2) = 1;      // a setting without a disparity
  hint.disparity.at<int16_t>(0, 3) = 16;   // a disparity with the hole setting
  hint.disparity.at<int16_t>(1, 0) = 16;   // a setting the sweep lacks
  hint.setting.at<uint8_t>(1, 0) = 12;
  hint.disparity.at<int16_t>(1, 1) = 64 * 16;  // beyond 1x64's range (0..63.94 px)
  hint.setting.at<uint8_t>(1, 1) = 0;
  hint.disparity.at<int16_t>(1, 2) = 70 * 16;  // also beyond it
  hint.setting.at<uint8_t>(1, 2) = 0;
  const HintConsistency result =
      CheckHintConsistency(hint.disparity, hint.setting, SweepConfig::Reference());
  const std::vector<std::string> expected = {
      "1 pixels have a negative disparity other than -1 (a hole whose winner found disparity 0)",
      "1 pixels have no disparity but a setting other than 255",
      "1 pixels have a disparity but the hole setting 255",
      "1 pixels name a setting the sweep of 12 does not have",
      "2 pixels have a disparity beyond the range of their winning setting"};
  EXPECT_EQ(result.problems, expected);
  EXPECT_DOUBLE_EQ(result.coverage, 6.0 / 8.0);
}

}  // namespace
}  // namespace depth_hints
