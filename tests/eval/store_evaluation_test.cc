// EvaluateStore and its reports on a made-up KITTI tree whose figures are known exactly.
#include "eval/store_evaluation.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "eval/hint_depth.h"
#include "store/hint_store_writer.h"
#include "store/npy_export.h"
#include "store/store_attributes.h"
#include "test_support.h"

namespace depth_hints {
namespace {

using testing::MakeScratchDir;

constexpr const char* kSequence = "2011_09_26/2011_09_26_drive_0001_sync";
constexpr int kWidth = 200, kHeight = 100;  // source; hints are 100 x 50

// fx = 100, baseline 0.5 (focal_baseline 50); the Velodyne at camera 2, looking along its z.
void WriteCalibration(const std::filesystem::path& root) {
  std::filesystem::create_directories(root / "2011_09_26");
  std::ofstream(root / "2011_09_26/calib_cam_to_cam.txt")
      << "calib_time: 09-Jan-2012 13:57:47\nR_rect_00: 1 0 0 0 1 0 0 0 1\n"
         "S_rect_02: 200 100\nP_rect_02: 100 0 100 0 0 100 50 0 0 0 1 0\n"
         "S_rect_03: 200 100\nP_rect_03: 100 0 100 -50 0 100 50 0 0 0 1 0\n";
  std::ofstream(root / "2011_09_26/calib_velo_to_cam.txt") << "R: 0 -1 0 0 0 -1 1 0 0\nT: 0 0 0\n";
}

// A wall 10 m ahead seen at 18 x 6 pixels of the Garg crop (columns 10..180, rows 45..95, every
// 10th), plus one point above the crop.
void WriteScan(const std::filesystem::path& root, int frame) {
  std::vector<float> values;
  const auto add = [&values](int col, int row) {
    const float depth = 10.f;  // Eigen pixel = round(u) - 1: u = col + 1
    values.insert(values.end(),
                  {depth, -(col + 1 - 100) * depth / 100.f, -(row + 1 - 50) * depth / 100.f, 0.f});
  };
  for (int row = 45; row <= 95; row += 10) {
    for (int col = 10; col <= 180; col += 10) add(col, row);
  }
  add(100, 5);
  const auto dir = root / kSequence / "velodyne_points/data";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / (FrameFileStem(frame) + ".bin"), std::ios::binary)
      .write(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
}

ImageRecord Record(int frame) {
  ImageRecord record;
  record.id = {kSequence, frame, Side::kLeft};
  record.source_width = kWidth;
  record.source_height = kHeight;
  record.status = ImageStatus::kDone;
  return record;
}

class StoreEvaluationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = MakeScratchDir("store_evaluation");
    root_ = dir_ / "kitti";
    WriteCalibration(root_);
    WriteScan(root_, 0);  // frame 1: no scan; frame 2: a broken one; frame 3: failed in the store
    std::filesystem::create_directories(root_ / kSequence / "velodyne_points/data");
    std::ofstream(root_ / kSequence / "velodyne_points/data/0000000002.bin") << "not a scan";

    StoreAttributes attributes;
    attributes.camera = HintCamera::Reference(kWidth / 2, kHeight / 2);
    attributes.sweep = SweepConfig::Reference();
    attributes.source_root = root_.string();
    const std::vector<ImageRecord> rows = {Record(0), Record(1), Record(2), Record(3)};
    HintStoreWriter writer((dir_ / "store.h5").string(), attributes, rows);
    // Raw disparity 36 = 2.25 px at the hint, 4.5 px at the source: 50 / 4.5 = 11.11 m; holes
    // in the left half of the hint, which covers ground-truth columns 10..90 at the source.
    FusedHint hint{cv::Mat(kHeight / 2, kWidth / 2, CV_16SC1, cv::Scalar(36)),
                   cv::Mat(kHeight / 2, kWidth / 2, CV_8UC1, cv::Scalar(0))};
    hint.disparity.colRange(0, kWidth / 4).setTo(0);
    hint.setting.colRange(0, kWidth / 4).setTo(kHoleSetting);
    for (size_t row = 0; row < 3; ++row) writer.WriteHint(row, EncodeHint(hint), rows[row]);
    ImageRecord failed = rows[3];
    failed.status = ImageStatus::kFailed;
    failed.error = "right image missing";
    writer.WriteFailure(3, failed);
    writer.Close();

    // The reference's hint of frame 0: 2.088 units everywhere at 100 x 50.
    const std::string reference = ReferenceHintPath((dir_ / "reference").string(), Record(0).id);
    std::filesystem::create_directories(std::filesystem::path(reference).parent_path());
    WriteNpyDepth(reference, cv::Mat(kHeight / 2, kWidth / 2, CV_32FC1, cv::Scalar(2.088f)));
  }

  std::filesystem::path dir_, root_;
};

TEST_F(StoreEvaluationTest, ScoresFusedAndReferenceHintsAndSaysWhyOthersAreNot) {
  const HintStoreReader store((dir_ / "store.h5").string());
  StoreEvaluationOptions options;
  options.reference_hints_dir = (dir_ / "reference").string();
  const DepthEvaluation evaluation = EvaluateStore(store, options, nullptr);
  ASSERT_EQ(evaluation.sources, (std::vector<std::string>{"fused", "reference"}));
  ASSERT_EQ(evaluation.images.size(), 4u);

  const ImageEvaluation& scored = evaluation.images[0];
  ASSERT_EQ(scored.outcome, ImageOutcome::kScored) << scored.error;
  const DepthScore& fused = *scored.scores[0];
  EXPECT_EQ(fused.gt_pixels, 108);  // the point above the crop does not count
  EXPECT_EQ(fused.scored_pixels, 54);
  EXPECT_DOUBLE_EQ(fused.coverage, 0.5);
  EXPECT_NEAR(fused.metrics.abs_rel, (50.0 / 4.5 - 10.0) / 10.0, 1e-6);
  EXPECT_NEAR(fused.metrics.rmse, 50.0 / 4.5 - 10.0, 1e-5);
  EXPECT_DOUBLE_EQ(fused.metrics.a1, 1.0);
  EXPECT_DOUBLE_EQ(fused.d1, 0.0);  // 4.5 px against 5 px

  // Reference units to metres: disparity 0.1 fx / 2.088 at the 100-px hint, twice that at the
  // source, depth 50 / it.
  const HintCamera reference_camera = HintCamera::Reference(kWidth / 2, kHeight / 2);
  const double reference_depth =
      50.0 / (2.0 * reference_camera.fx * reference_camera.baseline / 2.088);
  const DepthScore& reference = *scored.scores[1];
  EXPECT_EQ(reference.scored_pixels, 108);
  EXPECT_NEAR(reference.metrics.abs_rel, std::abs(reference_depth - 10.0) / 10.0, 1e-6);

  EXPECT_EQ(evaluation.images[1].outcome, ImageOutcome::kNoGroundTruth);
  EXPECT_EQ(evaluation.images[2].outcome, ImageOutcome::kFailed);
  EXPECT_NE(evaluation.images[2].error.find("0000000002.bin"), std::string::npos)
      << evaluation.images[2].error;
  EXPECT_EQ(evaluation.images[3].outcome, ImageOutcome::kNoHint);
  EXPECT_EQ(evaluation.images[3].error, "right image missing");

  const std::vector<GroupSummary> overall = SummarizeOverall(evaluation);
  ASSERT_EQ(overall.size(), 2u);
  EXPECT_EQ(overall[0].images, 1u);
  EXPECT_DOUBLE_EQ(overall[0].coverage, 0.5);
  EXPECT_DOUBLE_EQ(overall[0].metrics.abs_rel, fused.metrics.abs_rel);
  EXPECT_EQ(SummarizeBySequence(evaluation).size(), 2u);
}

TEST_F(StoreEvaluationTest, ReferenceHintsOfOtherImagesAreMissingNotFailed) {
  std::filesystem::remove_all(dir_ / "reference");
  std::filesystem::create_directories(dir_ / "reference");
  const HintStoreReader store((dir_ / "store.h5").string());
  StoreEvaluationOptions options;
  options.reference_hints_dir = (dir_ / "reference").string();
  const DepthEvaluation evaluation = EvaluateStore(store, options, nullptr);
  ASSERT_EQ(evaluation.images[0].outcome, ImageOutcome::kScored);
  EXPECT_FALSE(evaluation.images[0].scores[1]);
  EXPECT_EQ(SummarizeOverall(evaluation)[1].images, 0u);
  EXPECT_NE(FormatEvaluationText(evaluation).find("(no map)"), std::string::npos);
}

TEST_F(StoreEvaluationTest, DisparityAtSizeEqualsTheStoreReader) {
  const HintStoreReader store((dir_ / "store.h5").string());
  const cv::Mat ours = DisparityAtSize(store.ReadHint(0).disparity, {kWidth, kHeight});
  EXPECT_EQ(cv::norm(ours, store.ReadDisparity(0, {kWidth, kHeight}), cv::NORM_INF), 0.0);
}

TEST_F(StoreEvaluationTest, ReportsInTextJsonAndCsv) {
  const HintStoreReader store((dir_ / "store.h5").string());
  StoreEvaluationOptions options;
  options.reference_hints_dir = (dir_ / "reference").string();
  const DepthEvaluation evaluation = EvaluateStore(store, options, nullptr);

  const std::string text = FormatEvaluationText(evaluation);
  for (const char* needle : {"Per image", "Per sequence", "Overall", "no GT", "no hint", "failed",
                             "abs_rel", "D1", "Garg crop"}) {
    EXPECT_NE(text.find(needle), std::string::npos) << needle << " in\n" << text;
  }

  const nlohmann::json json = EvaluationJson(evaluation);
  EXPECT_EQ(json["images"].size(), 4u);
  EXPECT_EQ(json["images"][0]["scores"]["fused"]["scored_pixels"], 54);
  EXPECT_DOUBLE_EQ(json["overall"][0]["coverage"].get<double>(), 0.5);
  EXPECT_EQ(json["images"][1]["outcome"], "no GT");
  EXPECT_TRUE(json["sequences"][0]["d1"].is_number());

  std::istringstream csv(FormatEvaluationCsv(evaluation));
  std::string line;
  std::getline(csv, line);
  const auto columns = [](const std::string& row) {
    size_t count = 1;
    bool quoted = false;
    for (const char c : row) {
      if (c == '"') quoted = !quoted;
      count += c == ',' && !quoted;
    }
    return count;
  };
  const size_t header_columns = columns(line);
  EXPECT_EQ(header_columns, 18u);
  size_t rows = 0;
  while (std::getline(csv, line)) {
    EXPECT_EQ(columns(line), header_columns) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 2u /*frame 0*/ + 3u /*unscored*/ + 2u /*sequence*/ + 2u /*overall*/);
}

}  // namespace
}  // namespace depth_hints
