// PillowLanczosResize's arguments and layout; its pixels against Pillow are in
// pillow_reference_test.cc, its speed in pillow_resize_benchmark.cc.
#include "image/pillow_resize.h"

#include <stdexcept>
#include <utility>
#include <vector>

#include "test_support.h"

namespace depth_hints {
namespace {

cv::Mat RandomImage(cv::Size size, uint64_t seed) {
  cv::Mat image(size, CV_8UC3);
  cv::RNG(seed).fill(image, cv::RNG::UNIFORM, 0, 256);
  return image;
}

TEST(PillowLanczosResizeTest, RejectsBadArguments) {
  EXPECT_THROW(PillowLanczosResize(cv::Mat(), {4, 4}), std::invalid_argument);
  EXPECT_THROW(PillowLanczosResize(cv::Mat(4, 4, CV_8UC1), {2, 2}), std::invalid_argument);
  EXPECT_THROW(PillowLanczosResize(cv::Mat(4, 4, CV_16UC3), {2, 2}), std::invalid_argument);
  EXPECT_THROW(PillowLanczosResize(RandomImage({4, 4}, 1), {0, 2}), std::invalid_argument);
  EXPECT_THROW(PillowLanczosResize(RandomImage({4, 4}, 1), {2, -1}), std::invalid_argument);
}

TEST(PillowLanczosResizeTest, SameSizeIsACopy) {
  const cv::Mat image = RandomImage({13, 9}, 2);
  const cv::Mat out = PillowLanczosResize(image, image.size());
  EXPECT_EQ(cv::norm(out, image, cv::NORM_INF), 0);
  EXPECT_NE(out.data, image.data);
}

TEST(PillowLanczosResizeTest, RegionOfInterestEqualsItsCopy) {
  const cv::Mat image = RandomImage({300, 200}, 3);
  const cv::Mat roi = image(cv::Rect(17, 11, 250, 150));
  for (const cv::Size size : {cv::Size(101, 77), cv::Size(250, 40), cv::Size(33, 150)}) {
    EXPECT_EQ(cv::norm(PillowLanczosResize(roi, size), PillowLanczosResize(roi.clone(), size),
                       cv::NORM_INF),
              0)
        << size;
  }
}

TEST(PillowLanczosResizeTest, ConstantImageStaysConstant) {
  const cv::Mat image(37, 53, CV_8UC3, cv::Scalar(0, 128, 255));
  for (const cv::Size size : {cv::Size(11, 5), cv::Size(120, 90)}) {
    const cv::Mat out = PillowLanczosResize(image, size);
    EXPECT_EQ(cv::norm(out, cv::Mat(size, CV_8UC3, cv::Scalar(0, 128, 255)), cv::NORM_INF), 0);
  }
}

// The AVX2 copy of the inner sum against the baseline copy, byte for byte; a checkerboard of 0
// and 255 drives the sums past 0..255, where both must clip alike.
TEST(PillowLanczosResizeTest, BestCopyGivesTheBaselineBytes) {
  if (!UsesAvx2Kernels(KernelIsa::kBest)) {
    GTEST_SKIP() << "this CPU (or DEPTH_HINTS_KERNEL_ISA=baseline, or the build) gives no AVX2 "
                    "copy to compare";
  }
  cv::Mat checkerboard(75, 124, CV_8UC3);
  for (int y = 0; y < checkerboard.rows; ++y) {
    for (int x = 0; x < checkerboard.cols; ++x) {
      checkerboard.at<cv::Vec3b>(y, x) =
          (x + y) % 2 == 0 ? cv::Vec3b(0, 255, 0) : cv::Vec3b(255, 0, 255);
    }
  }
  const std::vector<std::pair<cv::Mat, cv::Size>> cases = {
      {RandomImage({1242, 375}, 4), {1024, 320}},
      {RandomImage({1242, 375}, 5), {640, 192}},
      {RandomImage({97, 61}, 6), {250, 33}},
      {RandomImage({5, 3}, 7), {1, 1}},
      {RandomImage({1, 200}, 8), {3, 97}},
      {checkerboard, {301, 29}},
      {checkerboard, {47, 180}}};
  for (const auto& [image, size] : cases) {
    const cv::Mat best = PillowLanczosResize(image, size, KernelIsa::kBest);
    const cv::Mat baseline = PillowLanczosResize(image, size, KernelIsa::kBaseline);
    EXPECT_EQ(cv::norm(best, baseline, cv::NORM_INF), 0) << image.size() << " -> " << size;
  }
}

}  // namespace
}  // namespace depth_hints
