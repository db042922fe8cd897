#include "synthetic/synthetic_sequence.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "eval/disparity_ground_truth.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

SyntheticSequenceOptions SmallOptions(uint32_t seed) {
  SyntheticSequenceOptions options;
  options.num_frames = 3;
  options.width = 320;
  options.height = 96;
  options.seed = seed;
  return options;
}

struct RenderedCase {
  std::string name;
  SyntheticSequenceOptions options;
  SyntheticFrame frame;
};

// Rendered once for the ground-truth tests: two small streets and one full-size frame.
const std::vector<RenderedCase>& Cases() {
  static const std::vector<RenderedCase> cases = [] {
    std::vector<RenderedCase> result;
    for (const uint32_t seed : {1u, 3u}) {
      const SyntheticSequenceOptions options = SmallOptions(seed);
      result.push_back(
          {"320x96 seed " + std::to_string(seed), options, RenderSyntheticFrame(options, 1)});
    }
    SyntheticSequenceOptions full;
    full.seed = 2;
    result.push_back({"1242x375 seed 2", full, RenderSyntheticFrame(full, 5)});
    return result;
  }();
  return cases;
}

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// "KEY: v0 v1 ..." lines of a KITTI calibration file.
std::map<std::string, std::vector<double>> ParseCalibration(const fs::path& path) {
  std::map<std::string, std::vector<double>> values;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::istringstream numbers(line.substr(colon + 1));
    std::vector<double>& entry = values[line.substr(0, colon)];
    for (double value; numbers >> value;) entry.push_back(value);
  }
  return values;
}

// Bilinear sample of channel c of a CV_8UC3 image at (x, y); x within [0, cols - 1].
float SampleBilinear(const cv::Mat& image, float x, int y, int c) {
  const int x0 = std::min(static_cast<int>(std::floor(x)), image.cols - 2);
  const float t = x - static_cast<float>(x0);
  const cv::Vec3b& a = image.at<cv::Vec3b>(y, x0);
  const cv::Vec3b& b = image.at<cv::Vec3b>(y, x0 + 1);
  return (1.f - t) * a[c] + t * b[c];
}

// Whether the left pixel (u, v) is seen by the right camera: the right view's disparity at the
// matching pixel and its neighbours agrees with the left one's.
bool SeenFromRight(const SyntheticFrame& frame, int u, int v) {
  const float d = frame.left.disparity.at<float>(v, u);
  const int ur = static_cast<int>(std::lround(u - d));
  if (ur < 1 || ur + 1 >= frame.right.disparity.cols) return false;
  for (int x = ur - 1; x <= ur + 1; ++x) {
    if (std::fabs(frame.right.disparity.at<float>(v, x) - d) > 0.5f) return false;
  }
  return true;
}

// Per pixel of a CV_8UC1 mask, the length of the run of non-zero pixels along its row through
// it (0 off the mask), CV_32SC1.
cv::Mat RunLengths(const cv::Mat& mask) {
  cv::Mat runs(mask.size(), CV_32SC1, cv::Scalar(0));
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      int end = x;
      while (end < mask.cols && mask.at<uint8_t>(y, end) != 0) ++end;
      for (int i = x; i < end; ++i) runs.at<int>(y, i) = end - x;
      x = end;
    }
  }
  return runs;
}

TEST(SyntheticSequenceTest, WritesKittiRawLayout) {
  const fs::path root = testing::MakeScratchDir("synthetic_layout");
  SyntheticSequenceOptions options = SmallOptions(1);
  options.drive = 7;
  const std::vector<ImageId> ids = WriteSyntheticSequence(root.string(), options);

  const std::string sequence = "2000_01_01/2000_01_01_drive_0007_sync";
  EXPECT_EQ(SyntheticSequenceName(options), sequence);
  ASSERT_EQ(ids.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(ids[i], (ImageId{sequence, i / 2, i % 2 == 0 ? Side::kLeft : Side::kRight}))
        << ToString(ids[i]);
  }
  EXPECT_TRUE(fs::is_regular_file(root / "2000_01_01" / "calib_cam_to_cam.txt"));
  for (const ImageId& id : ids) {
    SCOPED_TRACE(ToString(id));
    const fs::path dir = root / id.sequence;
    const std::string file = FrameFileStem(id.frame) + ".png";
    const cv::Mat image =
        cv::imread((dir / CameraFolder(id.side) / "data" / file).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(image.empty());
    EXPECT_EQ(image.type(), CV_8UC3);
    EXPECT_EQ(image.size(), cv::Size(320, 96));

    const fs::path disparity_path = dir / GroundTruthDisparityFolder(id.side) / file;
    EXPECT_EQ(cv::imread(disparity_path.string(), cv::IMREAD_UNCHANGED).type(), CV_16UC1);
    const cv::Mat disparity = ReadKitti16BitPng(disparity_path.string());
    ASSERT_FALSE(disparity.empty());
    EXPECT_EQ(disparity.type(), CV_32FC1);
    EXPECT_EQ(disparity.size(), cv::Size(320, 96));

    const cv::Mat mask =
        cv::imread((dir / ThinMaskFolder(id.side) / file).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(mask.empty());
    EXPECT_EQ(mask.type(), CV_8UC1);
    EXPECT_EQ(mask.size(), cv::Size(320, 96));
    EXPECT_EQ(cv::countNonZero(mask == 0) + cv::countNonZero(mask == 255), 320 * 96);
  }
  EXPECT_EQ(GroundTruthDisparityFolder(Side::kLeft), "disparity_02");
  EXPECT_EQ(GroundTruthDisparityFolder(Side::kRight), "disparity_03");
  EXPECT_EQ(ThinMaskFolder(Side::kLeft), "thin_mask_02");
  EXPECT_EQ(ThinMaskFolder(Side::kRight), "thin_mask_03");
}

TEST(SyntheticSequenceTest, CalibrationParsesBackToTheCamera) {
  const fs::path root = testing::MakeScratchDir("synthetic_calibration");
  SyntheticSequenceOptions options = SmallOptions(1);
  options.num_frames = 1;
  WriteSyntheticSequence(root.string(), options);
  const fs::path path = root / "2000_01_01" / "calib_cam_to_cam.txt";
  const auto calibration = ParseCalibration(path);

  for (const char* camera : {"00", "01", "02", "03"}) {
    for (const auto& [key, size] : std::map<std::string, size_t>{{"S_", 2},
                                                                 {"K_", 9},
                                                                 {"D_", 5},
                                                                 {"R_", 9},
                                                                 {"T_", 3},
                                                                 {"S_rect_", 2},
                                                                 {"R_rect_", 9},
                                                                 {"P_rect_", 12}}) {
      ASSERT_EQ(calibration.count(key + camera), 1u) << key + camera;
      EXPECT_EQ(calibration.at(key + camera).size(), size) << key + camera;
    }
  }
  EXPECT_EQ(calibration.count("calib_time"), 1u);
  EXPECT_EQ(calibration.count("corner_dist"), 1u);
  EXPECT_NE(ReadBytes(path).find("S_rect_02: 3.200000e+02 9.600000e+01\n"), std::string::npos);

  const SyntheticCamera camera = SyntheticSequenceCamera(options);
  EXPECT_NEAR(camera.focal, 721.5377 * 320 / 1242, 1e-9);
  EXPECT_DOUBLE_EQ(camera.cx, 159.5);
  EXPECT_DOUBLE_EQ(camera.cy, 47.5);
  EXPECT_DOUBLE_EQ(camera.baseline, 0.54);

  const std::vector<double>& p2 = calibration.at("P_rect_02");
  const std::vector<double>& p3 = calibration.at("P_rect_03");
  EXPECT_NEAR(p2[0], camera.focal, 1e-6 * camera.focal);
  EXPECT_NEAR(p2[5], camera.focal, 1e-6 * camera.focal);
  EXPECT_NEAR(p2[2], camera.cx, 1e-4);
  EXPECT_NEAR(p2[6], camera.cy, 1e-4);
  EXPECT_EQ(p2[3], 0.0);
  EXPECT_EQ(p2[10], 1.0);
  EXPECT_NEAR(p2[3] / p2[0] - p3[3] / p3[0], 0.54, 1e-5);
  EXPECT_EQ(calibration.at("S_rect_03"), (std::vector<double>{320, 96}));
  EXPECT_EQ(calibration.at("R_rect_00"), (std::vector<double>{1, 0, 0, 0, 1, 0, 0, 0, 1}));

  SyntheticSequenceOptions full;
  EXPECT_NEAR(SyntheticSequenceCamera(full).focal, 721.5377, 1e-9);
  EXPECT_DOUBLE_EQ(SyntheticSequenceCamera(full).cx, 620.5);
}

TEST(SyntheticSequenceTest, FilesHoldTheRenderedFrame) {
  const fs::path root = testing::MakeScratchDir("synthetic_files");
  const SyntheticSequenceOptions options = SmallOptions(4);
  WriteSyntheticSequence(root.string(), options);
  const SyntheticFrame frame = RenderSyntheticFrame(options, 2);
  const fs::path dir = root / SyntheticSequenceName(options);
  const std::string file = FrameFileStem(2) + ".png";
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const SyntheticView& view = frame.View(side);
    const cv::Mat image = cv::imread((dir / CameraFolder(side) / "data" / file).string());
    EXPECT_EQ(cv::norm(image, view.image, cv::NORM_INF), 0.0);
    const cv::Mat disparity =
        ReadKitti16BitPng((dir / GroundTruthDisparityFolder(side) / file).string());
    EXPECT_LE(cv::norm(disparity, view.disparity, cv::NORM_INF), 0.5 / 256 + 1e-6);
    const cv::Mat mask =
        cv::imread((dir / ThinMaskFolder(side) / file).string(), cv::IMREAD_UNCHANGED);
    EXPECT_EQ(cv::norm(mask, view.thin_mask, cv::NORM_INF), 0.0);
  }
}

TEST(SyntheticSequenceTest, SameSeedSameBytesOtherSeedOtherStreet) {
  SyntheticSequenceOptions options = SmallOptions(1);
  options.num_frames = 2;
  const fs::path first = testing::MakeScratchDir("synthetic_seed_a");
  const fs::path second = testing::MakeScratchDir("synthetic_seed_b");
  WriteSyntheticSequence(first.string(), options);
  WriteSyntheticSequence(second.string(), options);
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(first)) {
    if (!entry.is_regular_file()) continue;
    const fs::path relative = fs::relative(entry.path(), first);
    EXPECT_EQ(ReadBytes(entry.path()), ReadBytes(second / relative)) << relative;
    ++files;
  }
  EXPECT_EQ(files, 1 + 2 * 2 * 3);  // calibration; per frame and side image, disparity, mask

  const cv::Mat one = RenderSyntheticFrame(options, 0).left.image;
  options.seed = 5;
  const cv::Mat five = RenderSyntheticFrame(options, 0).left.image;
  cv::Mat difference;
  cv::absdiff(one, five, difference);
  EXPECT_GT(cv::mean(difference)[0], 15.0);

  options.seed = 1;
  cv::absdiff(one, RenderSyntheticFrame(options, 1).left.image, difference);
  EXPECT_GT(cv::mean(difference)[0], 5.0) << "the cameras move between frames";
}

TEST(SyntheticSequenceTest, RejectsInvalidOptionsAndFrames) {
  SyntheticSequenceOptions options = SmallOptions(1);
  EXPECT_THROW(RenderSyntheticFrame(options, 3), std::invalid_argument);
  EXPECT_THROW(RenderSyntheticFrame(options, -1), std::invalid_argument);
  options.width = 0;
  EXPECT_THROW(RenderSyntheticFrame(options, 0), std::invalid_argument);
  options = SmallOptions(1);
  options.supersampling = 0;
  EXPECT_THROW(
      WriteSyntheticSequence(testing::MakeScratchDir("synthetic_invalid").string(), options),
      std::invalid_argument);
}

TEST(SyntheticGroundTruthTest, DisparityIsFinitePositiveAndEncodable) {
  for (const RenderedCase& c : Cases()) {
    for (const Side side : {Side::kLeft, Side::kRight}) {
      SCOPED_TRACE(c.name + (side == Side::kLeft ? " left" : " right"));
      const cv::Mat& disparity = c.frame.View(side).disparity;
      ASSERT_EQ(disparity.type(), CV_32FC1);
      EXPECT_EQ(disparity.size(), cv::Size(c.options.width, c.options.height));
      EXPECT_TRUE(cv::checkRange(disparity));
      double lo = 0.0, hi = 0.0;
      cv::minMaxLoc(disparity, &lo, &hi);
      EXPECT_GT(lo, 1.0 / 256);
      EXPECT_LT(hi, 65535.0 / 256);
    }
  }
}

TEST(SyntheticGroundTruthTest, GroundIsTheCameraHeightBelow) {
  // The cameras' lane is clear: below the horizon, the middle column sees the ground plane, whose
  // disparity at row v is baseline * (v - cy) / height.
  for (const RenderedCase& c : Cases()) {
    SCOPED_TRACE(c.name);
    const SyntheticCamera camera = SyntheticSequenceCamera(c.options);
    const int u = c.options.width / 2;
    for (int v = c.options.height * 8 / 10; v < c.options.height; ++v) {
      const double expected = camera.baseline * (v - camera.cy) / kSyntheticCameraHeight;
      EXPECT_NEAR(c.frame.left.disparity.at<float>(v, u), expected, 1e-3 * expected) << v;
      EXPECT_NEAR(c.frame.right.disparity.at<float>(v, u), expected, 1e-3 * expected) << v;
    }
  }
}

TEST(SyntheticGroundTruthTest, LeftAndRightDisparitiesAgree) {
  for (const RenderedCase& c : Cases()) {
    SCOPED_TRACE(c.name);
    const SyntheticFrame& frame = c.frame;
    int left_consistent = 0, left_total = 0, right_consistent = 0, right_total = 0;
    for (int v = 0; v < c.options.height; ++v) {
      for (int u = 0; u < c.options.width; ++u) {
        const float d = frame.left.disparity.at<float>(v, u);
        const int ur = static_cast<int>(std::lround(u - d));
        if (ur >= 0 && ur < c.options.width) {
          ++left_total;
          left_consistent += std::fabs(frame.right.disparity.at<float>(v, ur) - d) < 0.5f;
        }
        const float dr = frame.right.disparity.at<float>(v, u);
        const int ul = static_cast<int>(std::lround(u + dr));
        if (ul >= 0 && ul < c.options.width) {
          ++right_total;
          right_consistent += std::fabs(frame.left.disparity.at<float>(v, ul) - dr) < 0.5f;
        }
      }
    }
    const double left_share = static_cast<double>(left_consistent) / left_total;
    const double right_share = static_cast<double>(right_consistent) / right_total;
    std::cout << c.name << ": consistent left " << left_share << ", right " << right_share << "\n";
    // Only occlusions disagree; they are a small part of a street.
    EXPECT_GT(left_share, 0.9);
    EXPECT_GT(right_share, 0.9);
  }
}

TEST(SyntheticGroundTruthTest, RightImageMatchesLeftAtTheGroundTruthDisparity) {
  for (const RenderedCase& c : Cases()) {
    SCOPED_TRACE(c.name);
    const SyntheticFrame& frame = c.frame;
    constexpr float kWrongBy = 3.f;
    double right_error = 0.0, wrong_error = 0.0;
    int pixels = 0;
    for (int v = 0; v < c.options.height; ++v) {
      for (int u = 0; u < c.options.width; ++u) {
        if (!SeenFromRight(frame, u, v)) continue;
        const float x = u - frame.left.disparity.at<float>(v, u);
        if (x - kWrongBy < 0.f || x + kWrongBy > c.options.width - 1) continue;
        const cv::Vec3b& left = frame.left.image.at<cv::Vec3b>(v, u);
        for (int ch = 0; ch < 3; ++ch) {
          right_error += std::fabs(left[ch] - SampleBilinear(frame.right.image, x, v, ch));
          wrong_error +=
              0.5 * (std::fabs(left[ch] - SampleBilinear(frame.right.image, x - kWrongBy, v, ch)) +
                     std::fabs(left[ch] - SampleBilinear(frame.right.image, x + kWrongBy, v, ch)));
        }
        ++pixels;
      }
    }
    ASSERT_GT(pixels, c.options.width * c.options.height / 2);
    right_error /= 3.0 * pixels;
    wrong_error /= 3.0 * pixels;
    std::cout << c.name << ": mean abs colour difference " << right_error << " at the disparity, "
              << wrong_error << " " << kWrongBy << " px off\n";
    EXPECT_LT(right_error, 4.0);
    EXPECT_LT(right_error, 0.3 * wrong_error);
  }
}

TEST(SyntheticGroundTruthTest, StereoSgbmRecoversTheDisparity) {
  // The textures must let the matcher that Depth Hints run find the true disparity.
  for (const RenderedCase& c : Cases()) {
    SCOPED_TRACE(c.name);
    const SyntheticFrame& frame = c.frame;
    double max_disparity = 0.0;
    cv::minMaxLoc(frame.left.disparity, nullptr, &max_disparity);
    const int disparities = 16 * (static_cast<int>(max_disparity) / 16 + 1);
    const auto sgbm =
        cv::StereoSGBM::create(0, disparities, 5, 8 * 3 * 25, 32 * 3 * 25, 1, 0, 10, 100, 2);
    cv::Mat raw;
    sgbm->compute(frame.left.image, frame.right.image, raw);
    int pixels = 0, matched = 0, within_1px = 0, within_3px = 0;
    for (int v = 0; v < raw.rows; ++v) {
      for (int u = disparities; u < raw.cols; ++u) {
        ++pixels;
        if (raw.at<int16_t>(v, u) <= 0) continue;
        ++matched;
        const float error =
            std::fabs(raw.at<int16_t>(v, u) / 16.f - frame.left.disparity.at<float>(v, u));
        within_1px += error < 1.f;
        within_3px += error < 3.f;
      }
    }
    std::cout << c.name << ": SGBM matched " << static_cast<double>(matched) / pixels
              << ", within 1 px " << static_cast<double>(within_1px) / matched << ", within 3 px "
              << static_cast<double>(within_3px) / matched << "\n";
    EXPECT_GT(matched, 0.85 * pixels);
    EXPECT_GT(within_1px, 0.85 * matched);
    EXPECT_GT(within_3px, 0.95 * matched);
  }
}

TEST(SyntheticGroundTruthTest, ThinMaskMarksASmallShareOfPixels) {
  for (const RenderedCase& c : Cases()) {
    for (const Side side : {Side::kLeft, Side::kRight}) {
      SCOPED_TRACE(c.name + (side == Side::kLeft ? " left" : " right"));
      const cv::Mat& mask = c.frame.View(side).thin_mask;
      ASSERT_EQ(mask.type(), CV_8UC1);
      const double share =
          static_cast<double>(cv::countNonZero(mask)) / (c.options.width * c.options.height);
      EXPECT_GT(share, 0.0005);
      EXPECT_LT(share, 0.05);
      // Thin in the world: through nearly every masked pixel, the masked run along the row or
      // the column is at most 0.2 m (the thickest pole) and a pixel across.
      const cv::Mat& disparity = c.frame.View(side).disparity;
      const cv::Mat row_runs = RunLengths(mask);
      const cv::Mat column_runs = RunLengths(mask.t()).t();
      int thin = 0;
      for (int v = 0; v < mask.rows; ++v) {
        for (int u = 0; u < mask.cols; ++u) {
          if (mask.at<uint8_t>(v, u) == 0) continue;
          // Metres per pixel at the pixel's depth: baseline / disparity.
          const double pixel = kSyntheticBaseline / disparity.at<float>(v, u);
          const int run = std::min(row_runs.at<int>(v, u), column_runs.at<int>(v, u));
          thin += run * pixel <= 0.2 + pixel;
        }
      }
      EXPECT_GT(thin, 0.95 * cv::countNonZero(mask));
    }
  }
}

}  // namespace
}  // namespace depth_hints
