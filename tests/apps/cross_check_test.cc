// generate --cross-check and --holes cross-check end to end on the synthetic sample, whose exact
// disparity is known: the check removes wrong hints more than right ones, the mode is more
// accurate than the reference rule, a failing hint gives way to the candidates consistent with
// the other view, shards make the same hints as one run, and a row without its
// other side is named in the summary and keeps the reference rule's hint.
#include "fusion/cross_check.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli_support.h"
#include "pipeline/generate_pipeline.h"
#include "store/hint_store_reader.h"
#include "store/store_attributes.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

// The sample at its own size with a small sweep (the truth is at the images' size).
constexpr char kNativeJob[] = " --quiet --native --sweep 1x32,3x32,3x48";

// The exact disparity (px; 0 = none) of a store row of the sample tree under `root`.
cv::Mat TrueDisparity(const fs::path& root, const ImageRecord& record) {
  const fs::path file = root / record.id.sequence /
                        (record.id.side == Side::kLeft ? "disparity_02" : "disparity_03") /
                        fmt::format("{:010d}.png", record.id.frame);
  cv::Mat raw = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  cv::Mat disparity;
  raw.convertTo(disparity, CV_64F, 1.0 / 256);
  return disparity;
}

// Pooled over a store's rows, on pixels with a true disparity.
struct Accuracy {
  double truth_pixels = 0, hinted = 0, error_sum = 0, bad = 0;  // bad: off by more than 1 px
  double coverage() const { return hinted / truth_pixels; }
  double epe() const { return error_sum / hinted; }
};

Accuracy Score(const std::string& store_path, const fs::path& root) {
  const HintStoreReader store(store_path);
  Accuracy accuracy;
  for (size_t row = 0; row < store.size(); ++row) {
    const cv::Mat truth = TrueDisparity(root, store.record(row));
    const cv::Mat hint = store.ReadDisparity(row);
    for (int y = 0; y < hint.rows; ++y) {
      for (int x = 0; x < hint.cols; ++x) {
        const double expected = truth.at<double>(y, x);
        if (expected <= 0) continue;
        ++accuracy.truth_pixels;
        const float disparity = hint.at<float>(y, x);
        if (disparity <= 0) continue;
        const double error = std::abs(disparity - expected);
        ++accuracy.hinted;
        accuracy.error_sum += error;
        accuracy.bad += error > 1.0;
      }
    }
  }
  return accuracy;
}

nlohmann::json ReadSummary(const std::string& store_path) {
  std::ifstream file(SummaryPath(store_path));
  return nlohmann::json::parse(file);
}

class CrossCheckSample : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testing::MakeScratchDir("cross_check");
    ASSERT_TRUE(testing::MakeSampleTree(dir_ / "kitti", 4));
  }
  // Runs generate with `options` on `split` (default: the sample's) into dir/NAME.h5.
  static std::string Generate(const std::string& name, const std::string& options,
                              const fs::path& split = {}) {
    const std::string store = (dir_ / (name + ".h5")).string();
    const fs::path list = split.empty() ? dir_ / "kitti/split.txt" : split;
    std::string output;
    EXPECT_EQ(
        testing::RunDepthHints("generate --kitti-root " + (dir_ / "kitti").string() + " --split " +
                                   list.string() + kNativeJob + options + " --out " + store,
                               &output),
        0)
        << output;
    return store;
  }
  static fs::path dir_;
};
fs::path CrossCheckSample::dir_;

TEST_F(CrossCheckSample, RemovesWrongHintsMoreThanRightOnes) {
  const std::string all = Generate("never_win", " --holes never-win");
  const std::string checked = Generate("never_win_checked", " --holes never-win --cross-check 2");
  const HintStoreReader all_store(all), checked_store(checked);
  EXPECT_EQ(checked_store.attributes().cross_check_pixels, 2.0f);
  EXPECT_EQ(all_store.attributes().cross_check_pixels, 0.0f);
  double removed = 0, removed_bad = 0, kept = 0, kept_bad = 0;
  for (size_t row = 0; row < all_store.size(); ++row) {
    const cv::Mat truth = TrueDisparity(dir_ / "kitti", all_store.record(row));
    const cv::Mat before = all_store.ReadDisparity(row), after = checked_store.ReadDisparity(row);
    for (int y = 0; y < before.rows; ++y) {
      for (int x = 0; x < before.cols; ++x) {
        const float hint = before.at<float>(y, x), left = after.at<float>(y, x);
        if (left > 0) {
          ASSERT_EQ(left, hint) << row;  // the check only removes hints
        }
        if (hint <= 0 || truth.at<double>(y, x) <= 0) continue;
        const bool bad = std::abs(hint - truth.at<double>(y, x)) > 1.0;
        (left > 0 ? kept : removed) += 1;
        (left > 0 ? kept_bad : removed_bad) += bad;
      }
    }
  }
  ASSERT_GT(removed, 0);
  std::printf("removed %.0f hints, %.3f of them off by > 1 px; kept %.0f, %.4f off\n", removed,
              removed_bad / removed, kept, kept_bad / kept);
  EXPECT_LT(removed, 0.2 * kept);
  EXPECT_GT(removed_bad / removed, 3 * kept_bad / kept);  // measured 0.163 vs 0.039
  const nlohmann::json summary = ReadSummary(checked);
  EXPECT_EQ(summary["images_cross_checked"], 8);
  EXPECT_EQ(summary["images_one_sided"], 0);
}

TEST_F(CrossCheckSample, TheModeIsMoreAccurateThanTheReferenceRule) {
  const std::string reference = Generate("reference", "");
  const std::string cross = Generate("cross", " --holes cross-check --keep-confidence");
  const HintStoreReader store(cross);
  EXPECT_EQ(store.attributes().holes.rule, HoleRule::kCrossCheck);
  EXPECT_EQ(store.attributes().cross_check_pixels, kDefaultCrossCheckPixels);
  EXPECT_EQ(store.attributes().holes.min_confidence, kDefaultCrossCheckMinConfidence);
  EXPECT_EQ(store.confidence_scale().rfind("cross-check: ", 0), 0u);
  const Accuracy ref = Score(reference, dir_ / "kitti"), mode = Score(cross, dir_ / "kitti");
  std::printf("reference: coverage %.4f EPE %.4f; cross-check: coverage %.4f EPE %.4f\n",
              ref.coverage(), ref.epe(), mode.coverage(), mode.epe());
  EXPECT_LT(mode.epe(), ref.epe());  // measured 0.313 vs 0.324 at coverage 0.8357 both
  EXPECT_LT(mode.bad / mode.hinted, ref.bad / ref.hinted);
  EXPECT_GT(mode.coverage(), 0.99 * ref.coverage());
}

// A store row's hint in raw 1/16 px, as the fusion made it.
cv::Mat RawDisparity(const HintStoreReader& store, size_t row) {
  cv::Mat raw;
  store.ReadDisparity(row).convertTo(raw, CV_16SC1, 16.0);
  return raw;
}

TEST_F(CrossCheckSample, FailingHintsGiveWayToConsistentCandidates) {
  // Hints above 128 (the highest cross-check confidence of a failing hint) pass the check:
  // never-win's passing hints, and where a hint fails, the winner of the candidates that agree
  // with the other view's hint, which passes against that hint by construction.
  const std::string checked = Generate("consistent_checked", " --holes never-win --cross-check 3");
  const std::string unchecked = Generate("consistent_unchecked", " --holes never-win");
  const std::string passing =
      Generate("consistent_passing", " --holes cross-check --cross-check 3 --min-confidence 129");
  const HintStoreReader checked_store(checked), unchecked_store(unchecked), passing_store(passing);
  int adopted = 0, failing = 0;
  for (size_t row = 0; row < passing_store.size(); ++row) {
    const ImageRecord& record = passing_store.record(row);
    const size_t other_row = record.id.side == Side::kLeft ? row + 1 : row - 1;  // frame order
    ASSERT_EQ(passing_store.record(other_row).id.frame, record.id.frame);
    const cv::Mat hint = RawDisparity(passing_store, row);
    const cv::Mat kept = RawDisparity(checked_store, row);
    const cv::Mat failed = (RawDisparity(unchecked_store, row) > 0) & (kept <= 0);
    const cv::Mat new_hints = (hint > 0) & failed;
    EXPECT_EQ(cv::countNonZero((hint > 0) & (kept > 0) & (hint != kept)), 0) << row;
    const cv::Mat passes =
        CrossCheckPasses(hint, RawDisparity(unchecked_store, other_row), record.id.side, 3.0f);
    EXPECT_EQ(cv::countNonZero(new_hints & (passes == 0)), 0) << row;
    adopted += cv::countNonZero(new_hints);
    failing += cv::countNonZero(failed);
  }
  std::printf("%d of %d failing hints replaced by consistent ones\n", adopted, failing);
  EXPECT_GT(adopted, 0);  // measured 668 of 19134
}

TEST_F(CrossCheckSample, ShardsMakeTheHintsOfOneRun) {
  const std::string options = " --holes cross-check --keep-confidence";
  const std::string single = Generate("single", options);
  // 8 rows in 3 shards: rows 0-1, 2-4, 5-7; frame 2's left (row 4) and right (row 5) are apart.
  std::vector<std::string> shards;
  for (int shard = 0; shard < 3; ++shard) {
    Generate("sharded", options + fmt::format(" --shard {}/3", shard));
    shards.push_back((dir_ / fmt::format("sharded.shard-{}-of-3.h5", shard)).string());
    const nlohmann::json summary = ReadSummary(shards.back());
    EXPECT_EQ(summary["images_one_sided"], 0) << shard;
  }
  const std::string merged = (dir_ / "sharded.h5").string();
  std::string output;
  ASSERT_EQ(
      testing::RunDepthHints(
          fmt::format("merge --out {} {} {} {}", merged, shards[0], shards[1], shards[2]), &output),
      0)
      << output;
  const HintStoreReader a(single), b(merged);
  ASSERT_EQ(a.size(), 8u);
  ASSERT_EQ(b.size(), 8u);
  for (size_t row = 0; row < a.size(); ++row) {
    EXPECT_EQ(cv::countNonZero(a.ReadDisparity(row) != b.ReadDisparity(row)), 0) << row;
    EXPECT_EQ(cv::countNonZero(a.ReadConfidence(row) != b.ReadConfidence(row)), 0) << row;
  }
}

TEST_F(CrossCheckSample, ARowWithoutItsOtherSideIsNamedAndKeepsTheReferenceHint) {
  const fs::path split = dir_ / "one_sided.txt";
  const std::string sequence = "2000_01_01/2000_01_01_drive_0001_sync";
  std::ofstream(split) << sequence << " 0 l\n" << sequence << " 0 r\n" << sequence << " 1 l\n";
  const std::string reference = Generate("one_sided_reference", "", split);
  const std::string cross = Generate("one_sided_cross", " --holes cross-check", split);
  const nlohmann::json summary = ReadSummary(cross);
  EXPECT_EQ(summary["images_cross_checked"], 2);
  EXPECT_EQ(summary["images_one_sided"], 1);
  EXPECT_EQ(summary["one_sided"], nlohmann::json::array({sequence + " 1 l"}));
  const HintStoreReader ref(reference), mode(cross);
  const cv::Mat expected = ref.ReadDisparity(2), hint = mode.ReadDisparity(2);
  cv::Mat expected_hints = expected > 0;
  EXPECT_EQ(cv::countNonZero((hint > 0) != expected_hints), 0);
  EXPECT_EQ(cv::countNonZero((hint != expected) & expected_hints), 0);
  // The checked rows differ from the reference rule's.
  EXPECT_GT(cv::countNonZero(mode.ReadDisparity(0) != ref.ReadDisparity(0)), 0);
}

}  // namespace
}  // namespace depth_hints
