// PillowLanczosResize's arguments and layout; its pixels against Pillow are in
// pillow_reference_test.cc, its speed in pillow_resize_benchmark.cc.
#include "image/pillow_resize.h"

#include <stdexcept>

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

}  // namespace
}  // namespace depth_hints
