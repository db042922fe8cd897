// generate --layout kitti-2015 / middlebury-2014 --native end to end on the shared frames:
// verify and inspect take the stores as they are, and the left hints, read back from the
// store, are scored against each corpus's ground truth, as `evaluate` scores them. Prints the
// table for the README.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "eval/disparity_ground_truth.h"
#include "eval/disparity_metrics.h"
#include "store/hint_store_reader.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;
using testing::SharedDir;

int RunCli(const std::string& args, std::string* output) {
  return testing::RunShell(testing::DepthHintsBinary() + " " + args, output);
}

// Generates the layout's store at native size and checks it with verify and inspect.
fs::path GenerateNative(const std::string& layout, const fs::path& root, const std::string& name) {
  const fs::path store = testing::MakeScratchDir(name) / "hints.h5";
  std::string output;
  EXPECT_EQ(RunCli("generate --quiet --layout " + layout + " --root " + root.string() +
                       " --native --out " + store.string(),
                   &output),
            0)
      << output;
  EXPECT_EQ(RunCli("verify " + store.string(), &output), 0) << output;
  EXPECT_NE(output.find("whole"), std::string::npos) << output;
  EXPECT_EQ(RunCli("inspect " + store.string(), &output), 0) << output;
  return store;
}

void PrintRow(const std::string& image, const DisparityScore& score, const BadPixelRule& rule) {
  fmt::print("| {} | {:.3f} | {:.3f} | {:.2f} | {} |\n", image, score.coverage, score.bad,
             score.epe, rule.Name());
}

// The sweep scaled to 1242 px: 80, 112, 160, 192 disparities. Measured with the default (reference)
// hole rule (coverage / D1 / EPE px): 000000_10 0.814 / 0.158 / 2.04, 000001_10 0.867 / 0.102 /
// 1.51, 000046_10 0.917 / 0.051 / 1.19 (with --holes never-win: 0.887 / 0.194 / 2.62, 0.915 /
// 0.119 / 1.71, 0.938 / 0.058 / 1.27).
TEST(StereoCorpusTest, Kitti2015NativeHintsAgainstDispOcc) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path root = SharedDir() / "data/kitti2015";
  const fs::path store_path = GenerateNative("kitti-2015", root, "corpus_kitti2015");
  const HintStoreReader store(store_path.string());
  EXPECT_EQ(store.camera().width, 1242);
  EXPECT_EQ(store.camera().height, 375);
  ASSERT_EQ(store.size(), 6u);  // 3 frames, both sides
  const BadPixelRule rule = BadPixelRule::KittiD1();
  int64_t gt_pixels = 0, scored_pixels = 0;
  double bad_pixels = 0.0;
  std::map<std::string, DisparityScore> scores;
  for (const char* name : {"000000_10", "000001_10", "000046_10"}) {
    SCOPED_TRACE(name);
    const std::optional<size_t> row = store.Find({std::string("training/") + name, 0, Side::kLeft});
    ASSERT_TRUE(row);
    EXPECT_FALSE(store.record(*row).calibration) << "the shared frames come without calibration";
    const cv::Mat truth =
        ReadKitti16BitPng((root / "training/disp_occ_0" / (std::string(name) + ".png")).string());
    const DisparityScore score = ScoreDisparity(store.ReadDisparity(*row), truth, rule);
    PrintRow(std::string("KITTI 2015 ") + name, score, rule);
    EXPECT_GT(score.coverage, 0.78);
    EXPECT_LT(score.bad, 0.18);
    EXPECT_LT(score.epe, 2.3);
    gt_pixels += score.gt_pixels;
    scored_pixels += score.scored_pixels;
    bad_pixels += score.bad * static_cast<double>(score.scored_pixels);
    scores[std::string("training/") + name + " 0 l"] = score;
  }

  // `evaluate` finds the layout in the store and scores the same way, pixel-weighted overall.
  std::string output;
  ASSERT_EQ(RunCli("evaluate --quiet --json " + store_path.string() + " 2>/dev/null", &output), 0)
      << output;
  const nlohmann::json report = nlohmann::json::parse(output);
  EXPECT_EQ(report["rule"], "D1");
  ASSERT_EQ(report["images"].size(), 6u);
  for (const nlohmann::json& image : report["images"]) {
    const std::string name = image["image"];
    if (name.back() == 'r') {
      EXPECT_EQ(image["outcome"], "no GT") << name;
      continue;
    }
    ASSERT_EQ(image["outcome"], "scored") << name;
    EXPECT_DOUBLE_EQ(image["score"]["bad"].get<double>(), scores.at(name).bad) << name;
    EXPECT_DOUBLE_EQ(image["score"]["epe"].get<double>(), scores.at(name).epe) << name;
  }
  EXPECT_EQ(report["overall"]["gt_pixels"], gt_pixels);
  EXPECT_DOUBLE_EQ(report["overall"]["coverage"].get<double>(),
                   static_cast<double>(scored_pixels) / static_cast<double>(gt_pixels));
  EXPECT_NEAR(report["overall"]["bad"].get<double>(),
              bad_pixels / static_cast<double>(scored_pixels), 1e-12);

  // A broken ground-truth file fails its image only, named, with the some-failed status.
  const fs::path copy = store_path.parent_path() / "kitti2015";
  fs::copy(root, copy, fs::copy_options::recursive);
  const fs::path broken = copy / "training/disp_occ_0/000001_10.png";
  fs::resize_file(broken, fs::file_size(broken) / 2);
  EXPECT_EQ(RunCli("evaluate --quiet --root " + copy.string() + " " + store_path.string() + " 2>&1",
                   &output),
            3)
      << output;
  EXPECT_NE(output.find(broken.string()), std::string::npos) << output;
  EXPECT_NE(output.find("training/000046_10 0 l      55068"), std::string::npos) << output;
}

// The sweep scaled to 741 px: 48, 64, 96, 112 disparities (the 48 ones cannot reach the scene's
// 63 px). Measured (coverage / bad-2.0 / EPE px): Motorcycle 0.902 / 0.094 / 1.55 with the default
// hole rule, 0.920 / 0.106 / 1.80 with never-win (metric depth abs rel 0.027 then).
TEST(StereoCorpusTest, Middlebury2014NativeHintsAgainstDisp0GT) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path root = SharedDir() / "data/middlebury";
  const HintStoreReader store(
      GenerateNative("middlebury-2014", root, "corpus_middlebury").string());
  ASSERT_EQ(store.size(), 2u);  // Motorcycle, both sides; the 2005/2006 scenes are not 2014's
  const std::optional<size_t> row =
      store.Find({"2014-MiddEval3-trainingQ/Motorcycle", 0, Side::kLeft});
  ASSERT_TRUE(row);
  const fs::path scene = root / "2014-MiddEval3-trainingQ/Motorcycle";
  const cv::Mat truth = ReadPfmDisparity((scene / "disp0GT.pfm").string());
  ASSERT_EQ(truth.size(), cv::Size(store.camera().width, store.camera().height));
  const BadPixelRule rule = BadPixelRule::Middlebury(2.f);
  const DisparityScore score = ScoreDisparity(store.ReadDisparity(*row), truth, rule);
  PrintRow("Middlebury 2014 Motorcycle (Q)", score, rule);
  EXPECT_GT(score.coverage, 0.85);
  EXPECT_LT(score.bad, 0.12);
  EXPECT_LT(score.epe, 2.0);

  // Metric depth from calib.txt (f, baseline, doffs) against the ground truth's own depth.
  const ImageRecord& record = store.record(*row);
  ASSERT_TRUE(record.calibration);
  const StereoCalibration& calibration = *record.calibration;
  EXPECT_FLOAT_EQ(calibration.fx, 999.421f);
  EXPECT_FLOAT_EQ(calibration.baseline, 0.193001f);
  EXPECT_FLOAT_EQ(calibration.doffs, 32.778f);
  const cv::Mat depth = store.ReadMetricDepth(*row);
  double relative_error = 0.0;
  int pixels = 0;
  for (int y = 0; y < truth.rows; ++y) {
    for (int x = 0; x < truth.cols; ++x) {
      const float gt = truth.at<float>(y, x), hint = depth.at<float>(y, x);
      if (gt <= 0.f || hint <= 0.f) continue;
      const double gt_depth = calibration.fx * calibration.baseline / (gt + calibration.doffs);
      relative_error += std::abs(hint - gt_depth) / gt_depth;
      ++pixels;
    }
  }
  ASSERT_GT(pixels, 0);
  relative_error /= pixels;
  fmt::print("Middlebury 2014 Motorcycle metric depth: abs rel {:.3f} over {} pixels\n",
             relative_error, pixels);
  EXPECT_LT(relative_error, 0.05);
}

}  // namespace
}  // namespace depth_hints
