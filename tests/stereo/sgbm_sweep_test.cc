#include "stereo/sgbm_sweep.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "test_support.h"

namespace depth_hints {
namespace {

// A real KITTI pair, reduced so that 24 matcher runs stay quick.
std::pair<cv::Mat, cv::Mat> SharedPair() {
  const auto dir = testing::SharedDir() / "data/kitti_raw/2011_09_26/2011_09_26_drive_0001_sync";
  cv::Mat left = cv::imread((dir / "image_02/data/0000000025.png").string());
  cv::Mat right = cv::imread((dir / "image_03/data/0000000025.png").string());
  cv::cvtColor(left, left, cv::COLOR_BGR2RGB);
  cv::cvtColor(right, right, cv::COLOR_BGR2RGB);
  cv::resize(left, left, cv::Size(512, 160), 0, 0, cv::INTER_AREA);
  cv::resize(right, right, cv::Size(512, 160), 0, 0, cv::INTER_AREA);
  return {left, right};
}

bool Identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

TEST(SgbmSweep, ReferenceSweepHasEightDistinctRuns) {
  const SweepPlan plan = PlanSweep(SweepConfig::Reference());
  ASSERT_EQ(plan.setting_of_run, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  ASSERT_EQ(plan.run_of_setting, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 4, 5, 6, 7}));
}

TEST(SgbmSweep, SharedRunsEqualEverySettingMatchedOnItsOwn) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const auto [left, right] = SharedPair();
  const SweepConfig config = SweepConfig::Reference();
  const SweepMatcher sweep(config);
  for (Side side : {Side::kLeft, Side::kRight}) {
    const std::vector<cv::Mat> runs = sweep.MatchAll(left, right, side);
    for (size_t setting = 0; setting < config.settings.size(); ++setting) {
      SweepConfig alone = config;
      alone.settings = {config.settings[setting]};
      const cv::Mat separate = SweepMatcher(alone).MatchRun(0, left, right, side);
      EXPECT_TRUE(Identical(separate, runs[sweep.plan().run_of_setting[setting]]))
          << "setting " << setting << " side " << SideLetter(side);
    }
  }
}

TEST(SgbmSweep, RightHintsAreFlippedMatchesOfTheFlippedPair) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const auto [left, right] = SharedPair();
  SweepConfig config = SweepConfig::Reference();
  config.settings = {{3, 64}};
  const SweepMatcher sweep(config);
  cv::Mat left_flipped, right_flipped;
  cv::flip(left, left_flipped, 1);
  cv::flip(right, right_flipped, 1);
  const cv::Mat as_left = sweep.MatchRun(0, right_flipped, left_flipped, Side::kLeft);
  cv::Mat expected;
  cv::flip(as_left, expected, 1);
  const cv::Mat right_hint = sweep.MatchRun(0, left, right, Side::kRight);
  EXPECT_TRUE(Identical(right_hint, expected));
  // Right-view disparities are valid mostly away from the right border, which the flipped
  // matcher cannot see.
  EXPECT_GT(cv::countNonZero(right_hint(cv::Rect(0, 0, 256, 160)) > 0),
            cv::countNonZero(right_hint(cv::Rect(448, 0, 64, 160)) > 0) * 4);
}

TEST(SgbmSweep, ParsesAndFormatsSweepSettings) {
  const auto settings = ParseSweepSettings("1x64,3x160");
  ASSERT_EQ(settings.size(), 2u);
  EXPECT_EQ(settings[1].block_size, 3);
  EXPECT_EQ(settings[1].num_disparities, 160);
  EXPECT_EQ(FormatSweepSettings(settings), "1x64,3x160");
  EXPECT_EQ(FormatSweepSettings(SweepConfig::Reference().settings),
            "1x64,1x96,1x128,1x160,2x64,2x96,2x128,2x160,3x64,3x96,3x128,3x160");
  for (const char* bad : {"", "3x", "x64", "3x65", "0x64", "3x64,", "3y64", "3x64x1"}) {
    EXPECT_THROW(ParseSweepSettings(bad), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace depth_hints
