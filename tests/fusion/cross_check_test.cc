#include "fusion/cross_check.h"

#include <gtest/gtest.h>

namespace depth_hints {
namespace {

// One row of raw disparities (1/16 px).
cv::Mat Row(std::vector<int16_t> values) { return cv::Mat(values, true).reshape(1, 1); }

TEST(CrossCheck, PassesWhereTheOtherViewAgreesAtTheMatchedPixel) {
  // Left pixel 6 has 4 px: its match is right pixel 2, which says 4.5 px (within 1, not 0.25).
  cv::Mat left = Row({0, 0, 0, 0, 0, 0, 64, 16, 160, 0});
  cv::Mat right = Row({0, 0, 72, 0, 0, 0, 16, 0, 0, 0});
  EXPECT_EQ(CrossCheckPasses(left, right, Side::kLeft, 1.0f).at<uint8_t>(0, 6), 1);
  EXPECT_EQ(CrossCheckPasses(left, right, Side::kLeft, 0.25f).at<uint8_t>(0, 6), 0);
  const cv::Mat passes = CrossCheckPasses(left, right, Side::kLeft, 1.0f);
  EXPECT_EQ(passes.at<uint8_t>(0, 7), 1);  // 1 px -> right pixel 6, 1 px there
  EXPECT_EQ(passes.at<uint8_t>(0, 8), 0);  // 10 px -> outside the image
  EXPECT_EQ(passes.at<uint8_t>(0, 0), 0);  // no hint
  EXPECT_EQ(cv::countNonZero(passes), 2);
  // The right view looks the other way: right pixel 2 (4.5 px) matches left pixel 7 (1 px).
  const cv::Mat right_passes = CrossCheckPasses(right, left, Side::kRight, 1.0f);
  EXPECT_EQ(right_passes.at<uint8_t>(0, 2), 0);
  EXPECT_EQ(right_passes.at<uint8_t>(0, 6), 1);  // 1 px -> left pixel 7, 1 px there
}

TEST(CrossCheck, ConfidencePutsEveryPassingHintAboveEveryFailingOne) {
  EXPECT_EQ(CrossCheckConfidence(0, true), 0);
  EXPECT_EQ(CrossCheckConfidence(1, false), 1);
  EXPECT_EQ(CrossCheckConfidence(255, false), 128);
  EXPECT_EQ(CrossCheckConfidence(1, true), 128);
  EXPECT_EQ(CrossCheckConfidence(255, true), 255);
  for (int base = 1; base < 255; ++base) {
    const auto value = static_cast<uint8_t>(base);
    EXPECT_LE(CrossCheckConfidence(value, false), CrossCheckConfidence(value + 1, false));
    EXPECT_LE(CrossCheckConfidence(value, true), CrossCheckConfidence(value + 1, true));
    EXPECT_LE(CrossCheckConfidence(value, false), CrossCheckConfidence(1, true));
  }
}

// A never-win hint of five pixels: hints at 0..3, the reference rule keeps 0 and 1, the
// confidence 200, 150, 200, 20.
FusedHint NeverWinHint() {
  FusedHint hint;
  hint.disparity = Row({16, 16, 16, 16, 0});
  hint.setting = cv::Mat(1, 5, CV_8UC1, cv::Scalar(3));
  hint.setting.at<uint8_t>(0, 4) = kHoleSetting;
  hint.confidence = cv::Mat(std::vector<uint8_t>{200, 150, 200, 20, 0}, true).reshape(1, 1);
  hint.reference_keeps = cv::Mat(std::vector<uint8_t>{1, 1, 0, 0, 0}, true).reshape(1, 1);
  return hint;
}

std::vector<int> HintedPixels(const FusedHint& hint) {
  std::vector<int> pixels;
  for (int x = 0; x < hint.disparity.cols; ++x) {
    if (hint.disparity.at<int16_t>(0, x) > 0) {
      pixels.push_back(x);
    } else {
      EXPECT_EQ(hint.setting.at<uint8_t>(0, x), kHoleSetting) << x;
    }
  }
  return pixels;
}

TEST(CrossCheck, EachHoleRuleKeepsItsHints) {
  // Pixels 0 and 2 pass the check, 1 and 3 fail.
  const cv::Mat passes = cv::Mat(std::vector<uint8_t>{1, 0, 1, 0, 0}, true).reshape(1, 1);
  const cv::Mat unchecked;
  using Pixels = std::vector<int>;
  EXPECT_EQ(HintedPixels(SelectCheckedHint(NeverWinHint(), passes, HoleRule::kReference, 0, false)),
            Pixels({0}));
  EXPECT_EQ(
      HintedPixels(SelectCheckedHint(NeverWinHint(), unchecked, HoleRule::kReference, 0, false)),
      Pixels({0, 1}));
  EXPECT_EQ(HintedPixels(SelectCheckedHint(NeverWinHint(), passes, HoleRule::kNeverWin, 0, false)),
            Pixels({0, 2}));
  EXPECT_EQ(
      HintedPixels(SelectCheckedHint(NeverWinHint(), passes, HoleRule::kConfidence, 100, false)),
      Pixels({0, 2}));
  EXPECT_EQ(
      HintedPixels(SelectCheckedHint(NeverWinHint(), unchecked, HoleRule::kConfidence, 100, false)),
      Pixels({0, 1, 2}));
  // The cross-check rule on the cross-check confidence: passing 228, 228; failing 76, 11.
  EXPECT_EQ(
      HintedPixels(SelectCheckedHint(NeverWinHint(), passes, HoleRule::kCrossCheck, 50, false)),
      Pixels({0, 1, 2}));
  EXPECT_EQ(
      HintedPixels(SelectCheckedHint(NeverWinHint(), passes, HoleRule::kCrossCheck, 128, false)),
      Pixels({0, 2}));
  // Without the other view: the reference rule's hints.
  EXPECT_EQ(
      HintedPixels(SelectCheckedHint(NeverWinHint(), unchecked, HoleRule::kCrossCheck, 50, false)),
      Pixels({0, 1}));
  const FusedHint kept = SelectCheckedHint(NeverWinHint(), passes, HoleRule::kCrossCheck, 50, true);
  EXPECT_DOUBLE_EQ(kept.coverage, 3.0 / 5.0);
  EXPECT_EQ(kept.confidence.at<uint8_t>(0, 0), CrossCheckConfidence(200, true));
  EXPECT_EQ(kept.confidence.at<uint8_t>(0, 1), 76);
  EXPECT_EQ(kept.confidence.at<uint8_t>(0, 3), 0);
  EXPECT_TRUE(kept.reference_keeps.empty());
  EXPECT_TRUE(SelectCheckedHint(NeverWinHint(), passes, HoleRule::kCrossCheck, 50, false)
                  .confidence.empty());
}

}  // namespace
}  // namespace depth_hints
