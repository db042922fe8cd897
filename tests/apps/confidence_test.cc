// The per-pixel confidence end to end: generate --keep-confidence stores it, the reader returns
// it, merge and verify keep and check it; evaluate --confidence scores it, inspect --pictures
// draws it, and the confidence hole rule against the reference rule on the shared LiDAR truth.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli_support.h"
#include "store/hint_store_reader.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

using testing::kSmallJob;

TEST(Confidence, KeptThroughGenerateReadMergeReencodingAndVerify) {
  const fs::path dir = testing::MakeScratchDir("confidence_store");
  ASSERT_TRUE(testing::MakeSampleTree(dir / "kitti", 4));
  const std::string inputs =
      testing::SampleInputs(dir / "kitti") + kSmallJob + " --keep-confidence";
  std::string output;
  const std::string single = (dir / "single.h5").string();
  ASSERT_EQ(testing::RunDepthHints("generate" + inputs + " --out " + single, &output), 0) << output;
  for (int shard = 0; shard < 2; ++shard) {
    ASSERT_EQ(
        testing::RunDepthHints("generate" + inputs + " --out " + (dir / "merged.h5").string() +
                                   " --shard " + std::to_string(shard) + "/2",
                               &output),
        0)
        << output;
  }
  const std::string merged = (dir / "merged.h5").string();
  ASSERT_EQ(testing::RunDepthHints("merge --out " + merged + " " +
                                       (dir / "merged.shard-0-of-2.h5").string() + " " +
                                       (dir / "merged.shard-1-of-2.h5").string(),
                                   &output),
            0)
      << output;
  ASSERT_EQ(testing::RunDepthHints("verify " + merged, &output), 0) << output;
  // Encoded again (another codec): the confidence too.
  const std::string recoded = (dir / "recoded.h5").string();
  ASSERT_EQ(testing::RunDepthHints("merge --codec szip --out " + recoded + " " +
                                       (dir / "merged.shard-0-of-2.h5").string() + " " +
                                       (dir / "merged.shard-1-of-2.h5").string(),
                                   &output),
            0)
      << output;
  ASSERT_EQ(testing::RunDepthHints("verify " + recoded, &output), 0) << output;

  const HintStoreReader a(single), b(merged), c(recoded);
  ASSERT_TRUE(c.HasConfidence());
  ASSERT_TRUE(a.HasConfidence());
  ASSERT_TRUE(b.HasConfidence());
  EXPECT_EQ(a.confidence_scale(), ConfidenceScale(ConfidenceSignal::kCombinedHole));
  ASSERT_EQ(a.size(), 8u);
  for (size_t row = 0; row < a.size(); ++row) {
    const cv::Mat confidence = a.ReadConfidence(row);
    EXPECT_EQ(cv::countNonZero(confidence != b.ReadConfidence(row)), 0) << row;
    EXPECT_EQ(cv::countNonZero(confidence != c.ReadConfidence(row)), 0) << row;
    // 0 exactly where there is no hint, and not one value everywhere.
    EXPECT_EQ(cv::countNonZero((confidence == 0) != (a.ReadDisparity(row) <= 0)), 0) << row;
    double low = 0, high = 0;
    cv::minMaxLoc(confidence, &low, &high, nullptr, nullptr, confidence > 0);
    EXPECT_LT(low, high) << row;
  }
  // A store without it has none, and is no bigger for it.
  const std::string plain = (dir / "plain.h5").string();
  ASSERT_EQ(testing::RunDepthHints(
                "generate" + testing::SampleInputs(dir / "kitti") + kSmallJob + " --out " + plain,
                &output),
            0)
      << output;
  EXPECT_FALSE(HintStoreReader(plain).HasConfidence());
  EXPECT_LT(fs::file_size(plain), fs::file_size(single));
}

// inspect --pictures on a store with a confidence: every sheet has the map; the sheet of an image
// with a LiDAR scan has its two sparsification curves, the one of an image without (drive 0023)
// says so, and the page's confidence table agrees.
TEST(Confidence, InspectDrawsTheCurvesWhereAnImageHasGroundTruth) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path dir = testing::MakeScratchDir("confidence_inspect");
  const std::string with_scan = "2011_09_26/2011_09_26_drive_0001_sync 0 l";
  const std::string without_scan = "2011_09_26/2011_09_26_drive_0023_sync 0 l";
  std::ofstream(dir / "split.txt") << with_scan << "\n" << without_scan << "\n";
  const std::string store = (dir / "hints.h5").string();
  std::string output;
  ASSERT_EQ(
      testing::RunDepthHints("generate --quiet --keep-confidence --kitti-root " +
                                 (testing::SharedDir() / "data/kitti_raw").string() + " --split " +
                                 (dir / "split.txt").string() + " --out " + store,
                             &output),
      0)
      << output;
  const fs::path pictures = dir / "pictures";
  ASSERT_EQ(
      testing::RunDepthHints("inspect --quiet " + store + " --pictures " + pictures.string() +
                                 " --image '" + with_scan + "' --image '" + without_scan + "'",
                             &output),
      0)
      << output;
  std::ifstream page_file(pictures / "index.html");
  const std::string page((std::istreambuf_iterator<char>(page_file)), {});
  const size_t table = page.find("<h2 id=\"confidence\">Confidence</h2>");
  ASSERT_NE(table, std::string::npos);
  const size_t scored = page.find("<td>abs rel AUSE 0.", table);
  const size_t absent =
      page.find("<td>no sparsification curves: this image has no ground truth", table);
  EXPECT_NE(scored, std::string::npos);
  EXPECT_NE(absent, std::string::npos);
  EXPECT_NE(page.find("delta &gt;= 1.25 AUSE 0.", table), std::string::npos);
  EXPECT_LT(scored, absent);  // in the order of the --image options
  std::vector<cv::Mat> sheets;
  for (const auto& entry : fs::directory_iterator(pictures / "images")) {
    sheets.push_back(cv::imread(entry.path().string()));
  }
  ASSERT_EQ(sheets.size(), 2u);
  // Both are 1024 px wide; the one with curves is two 448 px charts taller (and its note, a few
  // lines of text, differs in length).
  const int taller = std::abs(sheets[0].rows - sheets[1].rows);
  EXPECT_GE(taller, 2 * 448);
  EXPECT_LT(taller, 2 * 448 + 120);
}

// The confidence rule on the 22 shared images with LiDAR against the reference rule, with the
// signal and threshold chosen on the synthetic sample only (docs/hint-modes.md): at least the
// reference rule's coverage (measured 0.9340 vs 0.9339) and lower errors (abs rel 0.0739 vs
// 0.0760, sq rel 0.697 vs 0.746, delta<1.25 0.9477 vs 0.9453), both far better than never-win's;
// the confidence orders pixels by their error (the sparsification curve falls).
TEST(Confidence, ConfidenceRuleAgainstTheReferenceRuleOnLidar) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path dir = testing::MakeScratchDir("confidence_lidar");
  const fs::path reference = testing::SharedDir() / "reference_hints";
  const std::string inputs = " --quiet --kitti-root " +
                             (testing::SharedDir() / "data/kitti_raw").string() + " --split " +
                             (reference / "files.txt").string();
  std::map<std::string, nlohmann::json> overall;
  std::string output;
  for (const std::string holes : {"reference", "confidence", "never-win"}) {
    const std::string store = (dir / (holes + ".h5")).string();
    ASSERT_EQ(testing::RunDepthHints(
                  "generate" + inputs + " --holes " + holes + " --keep-confidence --out " + store,
                  &output),
              0)
        << output;
    ASSERT_EQ(testing::RunDepthHints("evaluate --quiet --json " + store, &output), 0) << output;
    const nlohmann::json report = nlohmann::json::parse(output);
    for (const nlohmann::json& entry : report["overall"]) {
      if (entry["source"] == "fused") overall[holes] = entry;
    }
    std::printf("--holes %s: coverage %.4f abs rel %.4f sq rel %.3f delta<1.25 %.4f\n",
                holes.c_str(), overall[holes]["coverage"].get<double>(),
                overall[holes]["abs_rel"].get<double>(), overall[holes]["sq_rel"].get<double>(),
                overall[holes]["a1"].get<double>());
  }
  const nlohmann::json& ref = overall["reference"];
  const nlohmann::json& confident = overall["confidence"];
  const nlohmann::json& never_win = overall["never-win"];
  EXPECT_GE(confident["coverage"].get<double>(), ref["coverage"].get<double>());
  EXPECT_LT(confident["coverage"].get<double>(), never_win["coverage"].get<double>());
  EXPECT_LT(confident["abs_rel"].get<double>(), never_win["abs_rel"].get<double>());
  EXPECT_LT(confident["abs_rel"].get<double>(), ref["abs_rel"].get<double>());
  EXPECT_LT(confident["sq_rel"].get<double>(), ref["sq_rel"].get<double>());
  EXPECT_GT(confident["a1"].get<double>(), ref["a1"].get<double>());

  ASSERT_EQ(testing::RunDepthHints(
                "evaluate --quiet --json --confidence " + (dir / "never-win.h5").string(), &output),
            0)
      << output;
  const nlohmann::json curves = nlohmann::json::parse(output)["curves"];
  ASSERT_EQ(curves.size(), 2u);
  for (const nlohmann::json& curve : curves) {
    const std::vector<double> error = curve["error_curve"], oracle = curve["oracle"];
    EXPECT_LT(error[6], 0.85 * error[0]) << curve["error"];  // 30 % removed
    EXPECT_GE(curve["ause"].get<double>(), 0.0);
    EXPECT_LE(oracle[6], error[6]);
  }
}

}  // namespace
}  // namespace depth_hints
