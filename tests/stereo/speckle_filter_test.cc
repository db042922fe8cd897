// The speckle filter against OpenCV's cv::filterSpeckles on maps made to hold regions of every
// size and shape: every pixel must be equal.
#include "stereo/speckle_filter.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <random>
#include <string>

namespace depth_hints {
namespace {

// Piecewise-constant patches of random disparities (some equal to new_value), each pixel
// nudged by noise, so that regions join and split at every max_difference tried.
cv::Mat RandomDisparity(int rows, int cols, int patch, int16_t new_value, std::mt19937* random) {
  std::uniform_int_distribution<int> level(-40, 1200), noise(-24, 24), chance(0, 99);
  cv::Mat patches(rows / patch + 1, cols / patch + 1, CV_16SC1);
  for (int y = 0; y < patches.rows; ++y) {
    for (int x = 0; x < patches.cols; ++x) {
      patches.at<int16_t>(y, x) = chance(*random) < 15 ? new_value : level(*random);
    }
  }
  cv::Mat disparity(rows, cols, CV_16SC1);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      const int16_t base = patches.at<int16_t>(y / patch, x / patch);
      const int roll = chance(*random);
      int16_t value = base == new_value ? new_value : static_cast<int16_t>(base + noise(*random));
      if (roll < 4) value = new_value;                                    // holes
      if (roll >= 96) value = static_cast<int16_t>(level(*random) * 16);  // lone outliers
      disparity.at<int16_t>(y, x) = value;
    }
  }
  return disparity;
}

void ExpectSameAsOpenCv(const cv::Mat& disparity, int16_t new_value, int max_region_pixels,
                        int max_difference, const std::string& what) {
  cv::Mat expected = disparity.clone(), actual = disparity.clone();
  cv::filterSpeckles(expected, new_value, max_region_pixels, max_difference);
  SpeckleWorkspace workspace;
  FilterSpeckles(actual, new_value, max_region_pixels, max_difference, &workspace);
  EXPECT_EQ(cv::countNonZero(actual != expected), 0)
      << what << " new value " << new_value << ", regions up to " << max_region_pixels
      << " pixels, max difference " << max_difference;
}

TEST(SpeckleFilter, EqualsOpenCvOnRandomMapsOfEverySize) {
  std::mt19937 random(20261218);
  int maps_changed = 0;
  for (const cv::Size size : {cv::Size(1, 1), cv::Size(7, 1), cv::Size(1, 9), cv::Size(33, 17),
                              cv::Size(160, 48), cv::Size(1024, 320)}) {
    for (const int patch : {1, 3, 8, 40}) {
      for (const int16_t new_value : {int16_t{-16}, int16_t{0}}) {
        const cv::Mat disparity =
            RandomDisparity(size.height, size.width, patch, new_value, &random);
        for (const int max_difference : {0, 1, 16, 32, 256}) {
          for (const int max_region_pixels : {0, 1, 4, 100, 1000, 100000}) {
            ExpectSameAsOpenCv(disparity, new_value, max_region_pixels, max_difference,
                               std::to_string(size.width) + "x" + std::to_string(size.height) +
                                   " patches of " + std::to_string(patch));
            cv::Mat filtered = disparity.clone();
            cv::filterSpeckles(filtered, new_value, max_region_pixels, max_difference);
            maps_changed += cv::countNonZero(filtered != disparity) > 0;
          }
        }
      }
    }
  }
  EXPECT_GT(maps_changed, 100) << "the maps should hold regions the filter removes";
}

// Regions that only join through a long detour (a comb and a spiral-like snake) and the
// reuse of one workspace for maps of different sizes.
TEST(SpeckleFilter, EqualsOpenCvOnCombsAndAcrossWorkspaceReuse) {
  cv::Mat comb(64, 96, CV_16SC1, cv::Scalar(-16));
  for (int x = 0; x < comb.cols; x += 2) comb.col(x).setTo(100 + x);  // teeth 2 apart
  comb.row(comb.rows - 1).setTo(100);                                 // joined at the bottom
  for (const int max_difference : {0, 1, 2, 200}) {
    for (const int max_region_pixels : {63, 64, 65, 2000, 5000}) {
      ExpectSameAsOpenCv(comb, -16, max_region_pixels, max_difference, "comb");
    }
  }
  std::mt19937 random(7);
  SpeckleWorkspace workspace;
  for (const cv::Size size : {cv::Size(300, 100), cv::Size(20, 5), cv::Size(128, 128)}) {
    const cv::Mat disparity = RandomDisparity(size.height, size.width, 4, -16, &random);
    cv::Mat expected = disparity.clone(), actual = disparity.clone();
    cv::filterSpeckles(expected, -16, 50, 32);
    FilterSpeckles(actual, -16, 50, 32, &workspace);
    EXPECT_EQ(cv::countNonZero(actual != expected), 0) << size;
  }
}

TEST(SpeckleFilter, RefusesOtherTypes) {
  cv::Mat bytes(4, 4, CV_8UC1, cv::Scalar(1));
  SpeckleWorkspace workspace;
  EXPECT_THROW(FilterSpeckles(bytes, 0, 10, 1, &workspace), std::invalid_argument);
}

}  // namespace
}  // namespace depth_hints
