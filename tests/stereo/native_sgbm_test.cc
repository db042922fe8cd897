// The native matcher against OpenCV itself: every pixel of every setting must be equal.
//
// By default this runs every shared KITTI raw pair (both sides) at 1024x320 with the reference
// sweep, two of them at native size, one KITTI 2015 pair and one Middlebury pair at native size,
// the synthetic street and random images; DEPTH_HINTS_FULL_EQUALITY=1 runs every pair of every
// corpus at native size too. DEPTH_HINTS_EQUALITY_LIMIT=N caps the pairs per corpus (the qemu
// run of the baseline kernels uses it).
#include "stereo/native_sgbm.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "image/image_io.h"
#include "image/pillow_resize.h"
#include "stereo/sgbm_sweep.h"
#include "synthetic_pair.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

bool FullEquality() {
  const char* full = std::getenv("DEPTH_HINTS_FULL_EQUALITY");
  return full != nullptr && std::string(full) == "1";
}

size_t PairLimit(size_t default_limit) {
  if (const char* limit = std::getenv("DEPTH_HINTS_EQUALITY_LIMIT")) {
    return static_cast<size_t>(std::max(0, std::atoi(limit)));
  }
  return FullEquality() ? SIZE_MAX : default_limit;
}

// Matches with both matchers and counts the pixels that differ, per run (the native one with
// the best kernels, or with DEPTH_HINTS_KERNEL_ISA=baseline the baseline ones).
void ExpectEqualToOpenCv(const SweepConfig& config, const cv::Mat& left, const cv::Mat& right,
                         const std::string& what) {
  const SweepMatcher opencv(config, MatcherKind::kOpenCv);
  const SweepMatcher native(config, MatcherKind::kNative);
  for (Side side : {Side::kLeft, Side::kRight}) {
    const std::vector<cv::Mat> expected = opencv.MatchAll(left, right, side);
    const std::vector<cv::Mat> actual = native.MatchAll(left, right, side);
    ASSERT_EQ(expected.size(), actual.size());
    for (size_t run = 0; run < expected.size(); ++run) {
      const SweepSetting& s = config.settings[opencv.plan().setting_of_run[run]];
      ASSERT_EQ(actual[run].size(), expected[run].size());
      ASSERT_EQ(actual[run].type(), CV_16SC1);
      const int differing = cv::countNonZero(actual[run] != expected[run]);
      EXPECT_EQ(differing, 0) << what << " side " << SideLetter(side) << " " << s.block_size << "x"
                              << s.num_disparities << " at " << left.cols << "x" << left.rows;
    }
  }
}

std::vector<std::pair<fs::path, fs::path>> KittiRawPairs() {
  std::vector<std::pair<fs::path, fs::path>> pairs;
  const fs::path root = testing::SharedDir() / "data/kitti_raw";
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const fs::path path = entry.path();
    if (path.extension() != ".png" || path.parent_path().parent_path().filename() != "image_02") {
      continue;
    }
    const fs::path right =
        path.parent_path().parent_path().parent_path() / "image_03/data" / path.filename();
    if (fs::exists(right)) pairs.emplace_back(path, right);
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// DEPTH_HINTS_EXPECT_KERNELS (set by the qemu test) names the kernels this CPU must get.
TEST(NativeSgbm, ReportsItsKernels) {
  const std::string best = BestKernelIsaName();
  EXPECT_TRUE(best == "avx2" || best == "baseline") << best;
  if (const char* expected = std::getenv("DEPTH_HINTS_EXPECT_KERNELS")) {
    EXPECT_EQ(best, expected);
  }
  std::printf("native SGBM kernels on this CPU: %s\n", best.c_str());
}

TEST(NativeSgbm, HandlesTheReferenceSweep) {
  const SweepConfig config = SweepConfig::Reference();
  const SweepPlan plan = PlanSweep(config);
  const NativeSweep native(config, plan.setting_of_run);
  for (size_t run = 0; run < plan.setting_of_run.size(); ++run) {
    EXPECT_TRUE(native.Handles(static_cast<int>(run), cv::Size(1024, 320), CV_8UC3)) << run;
    EXPECT_FALSE(native.Handles(static_cast<int>(run), cv::Size(1024, 320), CV_8UC1)) << run;
  }
  // Block size 5 can saturate OpenCV's int16 sums: left to OpenCV.
  SweepConfig wide = config;
  wide.settings = {{5, 64}};
  EXPECT_FALSE(NativeSweep(wide, {0}).Handles(0, cv::Size(1024, 320), CV_8UC3));
}

TEST(NativeSgbm, EqualsOpenCvOnSharedKittiPairsAt1024x320) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const auto pairs = KittiRawPairs();
  ASSERT_EQ(pairs.size(), 16u);
  const size_t limit = PairLimit(SIZE_MAX);
  for (size_t k = 0; k < std::min(limit, pairs.size()); ++k) {
    const cv::Mat left = PillowLanczosResize(ReadRgbImage(pairs[k].first.string()), {1024, 320});
    const cv::Mat right = PillowLanczosResize(ReadRgbImage(pairs[k].second.string()), {1024, 320});
    ExpectEqualToOpenCv(SweepConfig::Reference(), left, right, pairs[k].first.string());
  }
}

TEST(NativeSgbm, EqualsOpenCvOnSharedKittiPairsAtNativeSize) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const auto pairs = KittiRawPairs();
  const size_t limit = PairLimit(2);
  for (size_t k = 0; k < std::min(limit, pairs.size()); ++k) {
    // Spread the bounded subset over the drives.
    const size_t pick = limit >= pairs.size() ? k : k * pairs.size() / limit;
    ExpectEqualToOpenCv(SweepConfig::Reference(), ReadRgbImage(pairs[pick].first.string()),
                        ReadRgbImage(pairs[pick].second.string()), pairs[pick].first.string());
  }
}

TEST(NativeSgbm, EqualsOpenCvOnKitti2015AndMiddleburyAtNativeSize) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path data = testing::SharedDir() / "data";
  std::vector<std::pair<fs::path, fs::path>> kitti2015, middlebury;
  for (const auto& entry : fs::directory_iterator(data / "kitti2015/training/image_2")) {
    kitti2015.emplace_back(entry.path(),
                           data / "kitti2015/training/image_3" / entry.path().filename());
  }
  for (const auto& entry : fs::recursive_directory_iterator(data / "middlebury")) {
    const fs::path path = entry.path();
    if (path.filename() == "view1.png")
      middlebury.emplace_back(path, path.parent_path() / "view5.png");
    if (path.filename() == "im0.png") middlebury.emplace_back(path, path.parent_path() / "im1.png");
  }
  std::sort(kitti2015.begin(), kitti2015.end());
  std::sort(middlebury.begin(), middlebury.end());
  ASSERT_GE(kitti2015.size(), 1u);
  ASSERT_GE(middlebury.size(), 1u);
  const size_t limit = PairLimit(1);
  for (const auto* corpus : {&kitti2015, &middlebury}) {
    for (size_t k = 0; k < std::min(limit, corpus->size()); ++k) {
      const auto& [left, right] = (*corpus)[k];
      ExpectEqualToOpenCv(SweepConfig::Reference(), ReadRgbImage(left.string()),
                          ReadRgbImage(right.string()), left.string());
    }
  }
}

TEST(NativeSgbm, EqualsOpenCvOnTheSyntheticStreet) {
  const auto [left, right] = testing::SyntheticRgbPair(1024, 320);
  ExpectEqualToOpenCv(SweepConfig::Reference(), left, right, "synthetic frame 0");
}

// A textured random left image and a right image made of it shifted by a piecewise disparity,
// with noise, so that both matchers find real matches, ties and rejected pixels.
std::pair<cv::Mat, cv::Mat> RandomPair(int width, int height, std::mt19937* random) {
  cv::Mat coarse(std::max(2, height / 4), std::max(2, width / 4), CV_8UC3);
  cv::randu(coarse, 0, 256);
  cv::Mat left;
  cv::resize(coarse, left, cv::Size(width, height), 0, 0, cv::INTER_LINEAR);
  cv::Mat noise(height, width, CV_8UC3);
  cv::randu(noise, 0, 24);
  left += noise;
  cv::Mat right(height, width, CV_8UC3);
  std::uniform_int_distribution<int> shift(0, std::max(1, width / 3));
  const int d0 = shift(*random), d1 = shift(*random);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int d = x < width / 2 ? d0 : d1;
      right.at<cv::Vec3b>(y, x) = left.at<cv::Vec3b>(y, std::min(width - 1, x + d));
    }
  }
  cv::randu(noise, 0, 8);
  right += noise;
  return {left, right};
}

TEST(NativeSgbm, EqualsOpenCvOnRandomImagesOfOddSizes) {
  std::mt19937 random(13);
  struct Case {
    int width, height;
    std::vector<SweepSetting> settings;
  };
  std::vector<Case> cases = {
      {66, 9, {{1, 64}, {3, 64}}},           // 2 columns right of the disparity range
      {67, 5, {{2, 64}, {1, 16}, {3, 48}}},  // 3 columns
      {161, 3, {{1, 160}, {3, 144}}},
      {162, 1, {{3, 160}, {1, 64}}},  // one row
      {17, 2, {{1, 16}}},             // one column
      {60, 7, {{3, 64}, {1, 48}}},    // narrower than 64 disparities: all invalid there
      {211, 37, {{1, 32}, {2, 80}, {3, 112}, {1, 208}}},
      {333, 101, SweepConfig::Reference().settings},
  };
  for (int k = 0; k < 6; ++k) {
    std::uniform_int_distribution<int> width(40, 420), height(1, 90), count(1, 8), block(1, 3);
    Case c{width(random), height(random), {}};
    for (int s = 0; s < 3; ++s) c.settings.push_back({block(random), 16 * count(random)});
    cases.push_back(c);
  }
  for (const Case& c : cases) {
    const auto [left, right] = RandomPair(c.width, c.height, &random);
    SweepConfig config = SweepConfig::Reference();
    config.settings = c.settings;
    ExpectEqualToOpenCv(config, left, right, "random " + FormatSweepSettings(c.settings));
  }
}

TEST(NativeSgbm, BaselineKernelsEqualTheBestOnes) {
  std::mt19937 random(7);
  const auto [left, right] = RandomPair(300, 40, &random);
  const SweepConfig config = SweepConfig::Reference();
  const SweepMatcher best(config, MatcherKind::kNative, KernelIsa::kBest);
  const SweepMatcher baseline(config, MatcherKind::kNative, KernelIsa::kBaseline);
  const std::vector<cv::Mat> a = best.MatchAll(left, right, Side::kLeft);
  const std::vector<cv::Mat> b = baseline.MatchAll(left, right, Side::kLeft);
  ASSERT_EQ(a.size(), b.size());
  for (size_t run = 0; run < a.size(); ++run) {
    EXPECT_EQ(cv::countNonZero(a[run] != b[run]), 0) << run;
    EXPECT_GT(cv::countNonZero(a[run] > 0), 0) << run;
  }
}

}  // namespace
}  // namespace depth_hints
