// Disparity ground truth readers, and fused hints made at native size on the shared KITTI 2015
// and Middlebury frames scored against it.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "eval/disparity_ground_truth.h"
#include "eval/disparity_metrics.h"
#include "eval/ground_truth_error.h"
#include "eval/hint_depth.h"
#include "image/image_io.h"
#include "pipeline/hint_job.h"
#include "test_support.h"

namespace depth_hints {
namespace {

using testing::MakeScratchDir;
using testing::SharedDir;

void WritePfm(const std::filesystem::path& path, const std::vector<float>& bottom_up, int width,
              int height, const char* scale, bool big_endian) {
  std::ofstream file(path, std::ios::binary);
  file << "Pf\n" << width << " " << height << "\n" << scale << "\n";
  for (float value : bottom_up) {
    uint32_t word;
    std::memcpy(&word, &value, 4);
    if (big_endian) word = __builtin_bswap32(word);
    file.write(reinterpret_cast<const char*>(&word), 4);
  }
}

TEST(DisparityGroundTruthTest, PfmRowsBottomUpEitherByteOrderScaleNotApplied) {
  const auto dir = MakeScratchDir("pfm");
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> bottom_up = {1.5f, 2.5f, 3.5f, inf, 20.f, 30.f};  // 3x2
  WritePfm(dir / "little.pfm", bottom_up, 3, 2, "-0.003922", false);
  WritePfm(dir / "big.pfm", bottom_up, 3, 2, "1.0", true);
  for (const char* name : {"little.pfm", "big.pfm"}) {
    const cv::Mat values = ReadPfm((dir / name).string());
    ASSERT_EQ(values.size(), cv::Size(3, 2));
    EXPECT_EQ(values.at<float>(0, 0), inf) << name;  // the last stored row is the top one
    EXPECT_EQ(values.at<float>(0, 2), 30.f) << name;
    EXPECT_EQ(values.at<float>(1, 1), 2.5f) << name;
    const cv::Mat disparity = ReadPfmDisparity((dir / name).string());
    EXPECT_EQ(disparity.at<float>(0, 0), 0.f);
    EXPECT_EQ(disparity.at<float>(1, 2), 3.5f);
  }
  std::ofstream(dir / "truncated.pfm", std::ios::binary) << "Pf\n3 2\n-1.0\n0123456789";
  std::ofstream(dir / "colour.pfm", std::ios::binary) << "PF\n3 2\n-1.0\n";
  for (const char* name : {"truncated.pfm", "colour.pfm", "absent.pfm"}) {
    const std::string path = (dir / name).string();
    try {
      ReadPfm(path);
      ADD_FAILURE() << name;
    } catch (const GroundTruthError& error) {
      EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
    }
  }
}

TEST(DisparityGroundTruthTest, PngMapsCheckTheirBitDepth) {
  const auto dir = MakeScratchDir("disparity_png");
  cv::Mat sixteen(2, 2, CV_16UC1, cv::Scalar(0));
  sixteen.at<uint16_t>(0, 1) = 256 * 35 + 128;
  ASSERT_TRUE(cv::imwrite((dir / "kitti.png").string(), sixteen));
  const cv::Mat kitti = ReadKitti16BitPng((dir / "kitti.png").string());
  EXPECT_EQ(kitti.at<float>(0, 1), 35.5f);
  EXPECT_EQ(kitti.at<float>(0, 0), 0.f);
  cv::Mat eight(2, 2, CV_8UC1, cv::Scalar(0));
  eight.at<uint8_t>(1, 1) = 200;
  ASSERT_TRUE(cv::imwrite((dir / "middlebury.png").string(), eight));
  EXPECT_FLOAT_EQ(ReadScaledPngDisparity((dir / "middlebury.png").string(), 3.0).at<float>(1, 1),
                  200.f / 3.f);
  EXPECT_THROW(ReadKitti16BitPng((dir / "middlebury.png").string()), GroundTruthError);
  EXPECT_THROW(ReadScaledPngDisparity((dir / "kitti.png").string(), 2.0), GroundTruthError);
}

// Fused hint (reference sweep, reference camera at the image size) and each distinct run alone,
// as disparity in pixels of the image.
struct NativeHints {
  cv::Mat fused;
  std::vector<cv::Mat> runs;
};

NativeHints MakeNativeHints(const std::filesystem::path& left, const std::filesystem::path& right,
                            const SweepConfig& sweep = SweepConfig::Reference()) {
  StereoPair pair;
  pair.left = ReadRgbImage(left.string());
  pair.right = ReadRgbImage(right.string());
  pair.source_size = pair.left.size();
  const SweepMatcher matcher(sweep);
  FusionWorkspace workspace;
  const FusedHint hint =
      MakeHint(pair, Side::kLeft, matcher, HintCamera::Reference(pair.left.cols, pair.left.rows),
               FusionOptions{{HoleRule::kNeverWin}}, &workspace);  // as measured below
  NativeHints hints;
  hints.fused = DisparityAtSize(hint.disparity, pair.source_size);
  for (const cv::Mat& run : matcher.MatchAll(pair.left, pair.right, Side::kLeft)) {
    hints.runs.push_back(DisparityAtSize(run, pair.source_size));
  }
  return hints;
}

// Share of the ground-truth pixels that have a hint that is not bad.
double CorrectShare(const DisparityScore& score) { return score.coverage * (1.0 - score.bad); }

// Fused hints fill pixels that single settings leave empty, at a D1 in the range of the single
// settings' own: more ground-truth pixels get a correct disparity than with any setting alone.
// Measured (fused D1 / EPE / coverage / correct share; best single-setting correct share):
// 000000 0.195 / 2.47 / 0.899 / 0.723; 0.687. 000001 0.130 / 1.98 / 0.934 / 0.812; 0.742.
// 000046 0.061 / 1.29 / 0.947 / 0.889; 0.873.
TEST(DisparityBenchmarkTest, KittiStereo2015FusedHintsAgainstDispOcc) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const auto training = SharedDir() / "data/kitti2015/training";
  struct Frame {
    const char* name;
    double max_d1, max_epe, min_coverage;
  };
  for (const Frame& frame :
       {Frame{"000000_10", 0.22, 2.8, 0.88}, Frame{"000001_10", 0.15, 2.3, 0.92},
        Frame{"000046_10", 0.075, 1.5, 0.93}}) {
    SCOPED_TRACE(frame.name);
    const std::string file = std::string(frame.name) + ".png";
    const cv::Mat truth = ReadKitti16BitPng((training / "disp_occ_0" / file).string());
    const NativeHints hints =
        MakeNativeHints(training / "image_2" / file, training / "image_3" / file);
    const DisparityScore fused = ScoreDisparity(hints.fused, truth, BadPixelRule::KittiD1());
    EXPECT_LT(fused.bad, frame.max_d1);
    EXPECT_GT(fused.bad, 0.5 * frame.max_d1);
    EXPECT_LT(fused.epe, frame.max_epe);
    EXPECT_GT(fused.coverage, frame.min_coverage);
    ASSERT_EQ(hints.runs.size(), 8u);
    double worst_single_d1 = 0.0;
    for (const cv::Mat& run : hints.runs) {
      const DisparityScore single = ScoreDisparity(run, truth, BadPixelRule::KittiD1());
      EXPECT_GT(fused.coverage, single.coverage);
      EXPECT_GT(CorrectShare(fused), CorrectShare(single) + 0.01);
      worst_single_d1 = std::max(worst_single_d1, single.bad);
    }
    // Measured worst single-setting D1: 0.173, 0.157, 0.062 (fused below it on two frames).
    EXPECT_LT(fused.bad, worst_single_d1 + 0.03);
  }
}

// The reference sweep at each scene's native size. Scenes whose disparities exceed 64 px (Art,
// Cloth3, Wood2: maxima 75, 83, 109 px at 463-653 px wide, far more of the width than KITTI's)
// get wrong candidates from the settings with fewer disparities, which sometimes win: a sweep of
// only the settings that cover the scene's range has a lower bad-2.0 but also a lower coverage.
// Measured (reference sweep bad-2.0 / EPE / coverage / correct share; covering sweep bad-2.0):
// Motorcycle 0.089 / 1.55 / 0.890 / 0.810; (the same sweep). Art 0.171 / 2.64 / 0.791 / 0.656;
// 0.154. Cloth3 0.038 / 0.83 / 0.882 / 0.849; 0.018. Wood2 0.069 / 2.38 / 0.869 / 0.809; 0.020.
TEST(DisparityBenchmarkTest, MiddleburyFusedHintsAgainstPfmAndScaledPng) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const auto root = SharedDir() / "data/middlebury";
  struct Scene {
    std::string folder, left, right;
    cv::Mat truth;
    double max_bad, max_epe, min_coverage;
  };
  const std::vector<Scene> scenes = {
      {"2014-MiddEval3-trainingQ/Motorcycle", "im0.png", "im1.png",
       ReadPfmDisparity((root / "2014-MiddEval3-trainingQ/Motorcycle/disp0GT.pfm").string()), 0.11,
       1.8, 0.86},
      {"2005-ThirdSize/Art", "view1.png", "view5.png",
       ReadScaledPngDisparity((root / "2005-ThirdSize/Art/disp1.png").string(), 3.0), 0.2, 3.0,
       0.76},
      {"2006-HalfSize/Cloth3", "view1.png", "view5.png",
       ReadScaledPngDisparity((root / "2006-HalfSize/Cloth3/disp1.png").string(), 2.0), 0.05, 1.1,
       0.85},
      {"2006-HalfSize/Wood2", "view1.png", "view5.png",
       ReadScaledPngDisparity((root / "2006-HalfSize/Wood2/disp1.png").string(), 2.0), 0.085, 2.8,
       0.84},
  };
  for (const Scene& scene : scenes) {
    SCOPED_TRACE(scene.folder);
    const auto folder = root / scene.folder;
    const NativeHints hints = MakeNativeHints(folder / scene.left, folder / scene.right);
    const BadPixelRule rule = BadPixelRule::Middlebury();
    const DisparityScore fused = ScoreDisparity(hints.fused, scene.truth, rule);
    EXPECT_LT(fused.bad, scene.max_bad);
    EXPECT_GT(fused.bad, 0.3 * scene.max_bad);
    EXPECT_LT(fused.epe, scene.max_epe);
    EXPECT_GT(fused.coverage, scene.min_coverage);
    for (const cv::Mat& run : hints.runs) {
      const DisparityScore single = ScoreDisparity(run, scene.truth, rule);
      EXPECT_GT(fused.coverage, single.coverage);
      EXPECT_GT(CorrectShare(fused), CorrectShare(single));
    }

    double max_disparity = 0.0;
    cv::minMaxLoc(scene.truth, nullptr, &max_disparity);
    if (max_disparity < 64.0) continue;
    SweepConfig covering = SweepConfig::Reference();
    covering.settings.erase(std::remove_if(covering.settings.begin(), covering.settings.end(),
                                           [&](const SweepSetting& setting) {
                                             return setting.num_disparities <= max_disparity;
                                           }),
                            covering.settings.end());
    const DisparityScore covered =
        ScoreDisparity(MakeNativeHints(folder / scene.left, folder / scene.right, covering).fused,
                       scene.truth, rule);
    EXPECT_LT(covered.bad, fused.bad);
    EXPECT_LT(covered.coverage, fused.coverage);
  }
}

}  // namespace
}  // namespace depth_hints
