// generate from a CSV manifest: bad lines named once with the rest done, sides, calibration in
// the store, native size and the sweep scaled with the width.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli_support.h"
#include "store/hint_store_reader.h"
#include "store/store_attributes.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

using testing::kSmallJob;

// A synthetic stereo sequence of `frames` 320x100 pairs; returns the folder of its images,
// left_<n>.png and right_<n>.png.
fs::path SamplePairs(const std::string& name, int frames) {
  const fs::path root = testing::MakeScratchDir(name);
  EXPECT_TRUE(testing::MakeSampleTree(root / "kitti", frames));
  const fs::path drive = root / "kitti/2000_01_01/2000_01_01_drive_0001_sync";
  fs::create_directories(root / "pairs");
  for (int frame = 0; frame < frames; ++frame) {
    char stem[16];
    std::snprintf(stem, sizeof(stem), "%010d.png", frame);
    fs::copy_file(drive / "image_02/data" / stem,
                  root / "pairs" / ("left_" + std::to_string(frame) + ".png"));
    fs::copy_file(drive / "image_03/data" / stem,
                  root / "pairs" / ("right_" + std::to_string(frame) + ".png"));
  }
  return root / "pairs";
}

nlohmann::json ReadSummary(const fs::path& store) {
  std::ifstream file(fs::path(store).replace_extension(".summary.json"));
  return nlohmann::json::parse(file);
}

TEST(Manifest, NamesEveryBadLineOnceAndDoesTheGoodOnes) {
  const fs::path pairs = SamplePairs("manifest_cli", 4);
  cv::Mat small = cv::imread((pairs / "right_3.png").string());
  cv::resize(small, small, cv::Size(300, 100));
  cv::imwrite((pairs / "right_3.png").string(), small);
  const fs::path manifest = pairs.parent_path() / "lists" / "pairs.csv";
  fs::create_directories(manifest.parent_path());
  std::ofstream(manifest) << "id,left,right,fx,baseline\n"
                             "calibrated,../pairs/left_0.png,../pairs/right_0.png,185.6,0.54\n"
                             "short,../pairs/left_1.png\n"
                             "unreadable,../pairs/left_1.png,../pairs/nope.png,,\n"
                             "negative,../pairs/left_1.png,../pairs/right_1.png,-185.6,0.54\n"
                             "plain,../pairs/left_2.png,../pairs/right_2.png,,\n"
                             "mismatch,../pairs/left_3.png,../pairs/right_3.png,,\n";
  const fs::path store = pairs.parent_path() / "hints.h5";
  std::string output;
  EXPECT_EQ(testing::RunDepthHints("generate --manifest " + manifest.string() + " --sides left" +
                                       " --out " + store.string() + kSmallJob,
                                   &output),
            3)
      << output;
  EXPECT_NE(output.find("2 of 6 images done, 4 failed"), std::string::npos) << output;
  const std::string csv = manifest.string();
  for (const std::string& expected :
       {csv + ":3: missing column 'right'",
        csv + ":4: missing right image " + (pairs / "nope.png").string(),
        csv + ":5: fx '-185.6' is not a positive number", std::string("differ in size")}) {
    EXPECT_NE(output.find(expected), std::string::npos) << "no '" << expected << "' in\n" << output;
  }
  const nlohmann::json summary = ReadSummary(store);
  EXPECT_EQ(summary["failures"].size(), 4u);

  const HintStoreReader reader(store.string());
  ASSERT_EQ(reader.size(), 6u);
  EXPECT_EQ(reader.split_path(), fs::absolute(manifest).string());
  EXPECT_EQ(reader.source_root(), fs::absolute(manifest.parent_path()).string());
  const ImageRecord& calibrated = reader.record(0);
  EXPECT_EQ(calibrated.id, (ImageId{"calibrated", 0, Side::kLeft}));
  ASSERT_EQ(calibrated.status, ImageStatus::kDone);
  ASSERT_TRUE(calibrated.calibration);
  EXPECT_FLOAT_EQ(calibrated.calibration->fx, 185.6f);
  EXPECT_FLOAT_EQ(calibrated.calibration->baseline, 0.54f);
  EXPECT_EQ(calibrated.source_width, 320);
  // Metres from the row's calibration: fx * baseline over the disparity at the source width.
  const cv::Mat disparity = reader.ReadDisparity(0, cv::Size(320, 100));
  const cv::Mat metric = reader.ReadMetricDepth(0, cv::Size(320, 100));
  int checked = 0;
  for (int y = 0; y < 100; ++y) {
    for (int x = 0; x < 320; ++x) {
      const float d = disparity.at<float>(y, x);
      if (d <= 0) continue;
      ++checked;
      ASSERT_NEAR(metric.at<float>(y, x), 185.6 * 0.54 / d, 1e-3 * 185.6 * 0.54 / d);
    }
  }
  EXPECT_GT(checked, 320 * 100 / 2);

  EXPECT_EQ(reader.record(1).id.frame, -1) << "a line without its right column names no pair";
  EXPECT_EQ(reader.record(1).id.sequence, "short,../pairs/left_1.png");
  EXPECT_EQ(reader.record(4).id, (ImageId{"plain", 0, Side::kLeft}));
  EXPECT_EQ(reader.record(4).status, ImageStatus::kDone);
  EXPECT_FALSE(reader.record(4).calibration);
  EXPECT_THROW(reader.ReadMetricDepth(4), StoreError);
  EXPECT_EQ(reader.record(5).status, ImageStatus::kFailed);

  // verify and inspect take such a store as any other.
  EXPECT_EQ(testing::RunDepthHints("verify " + store.string(), &output), 3) << output;
  EXPECT_NE(output.find("whole, but some images failed"), std::string::npos) << output;
  EXPECT_EQ(testing::RunDepthHints("inspect " + store.string(), &output), 0) << output;
}

TEST(Manifest, BothSidesNativeSizeAndASweepScaledWithTheWidth) {
  const fs::path pairs = SamplePairs("manifest_native", 3);
  cv::Mat other = cv::imread((pairs / "left_2.png").string());
  cv::resize(other, other, cv::Size(288, 100));
  cv::imwrite((pairs / "left_2.png").string(), other);
  cv::imwrite((pairs / "right_2.png").string(),
              cv::Mat(cv::Size(288, 100), CV_8UC3, cv::Scalar(90, 100, 110)));
  const fs::path manifest = pairs / "pairs.csv";
  std::ofstream(manifest) << "id,left,right\n"
                             "a,left_0.png,right_0.png\n"
                             "b,left_1.png,right_1.png\n"
                             "other_size,left_2.png,right_2.png\n";
  const fs::path store = pairs / "native.h5";
  std::string output;
  EXPECT_EQ(testing::RunDepthHints("generate --quiet --native --manifest " + manifest.string() +
                                       " --out " + store.string(),
                                   &output),
            3)
      << output;
  EXPECT_NE(output.find("4 of 6 images done, 2 failed"), std::string::npos) << output;
  EXPECT_NE(
      output.find((pairs / "left_2.png").string() + " is 288x100, but this store holds the "
                                                    "native size of its first image, 320x100"),
      std::string::npos)
      << output;

  const HintStoreReader reader(store.string());
  const StoreAttributes& attributes = reader.attributes();
  EXPECT_EQ(attributes.camera.width, 320);
  EXPECT_EQ(attributes.camera.height, 100);
  // The reference's 64, 96, 128, 160 at 320 / 1024 of their width, in multiples of 16.
  EXPECT_EQ(FormatSweepSettings(attributes.sweep.settings),
            "1x16,1x32,1x48,1x48,2x16,2x32,2x48,2x48,3x16,3x32,3x48,3x48");
  ASSERT_EQ(reader.size(), 6u);
  const std::vector<ImageId> expected_ids = {
      {"a", 0, Side::kLeft},  {"a", 0, Side::kRight},         {"b", 0, Side::kLeft},
      {"b", 0, Side::kRight}, {"other_size", 0, Side::kLeft}, {"other_size", 0, Side::kRight}};
  for (size_t row = 0; row < reader.size(); ++row) {
    EXPECT_EQ(reader.record(row).id, expected_ids[row]) << row;
    EXPECT_EQ(reader.record(row).status, row < 4 ? ImageStatus::kDone : ImageStatus::kFailed);
  }
  EXPECT_GT(reader.record(1).coverage, 0.5f);
  EXPECT_EQ(testing::RunDepthHints("verify " + store.string(), &output), 3) << output;
  EXPECT_NE(output.find("whole, but some images failed"), std::string::npos) << output;
}

TEST(Manifest, TheKittiRawLayoutIsAKittiRootWithASplit) {
  const fs::path pairs = SamplePairs("manifest_kitti_raw", 2);
  const fs::path kitti = pairs.parent_path() / "kitti";
  const std::string split = " --split " + (kitti / "split.txt").string();
  std::string output;
  for (const std::string& inputs : {"--kitti-root " + kitti.string() + split,
                                    "--layout kitti-raw --root " + kitti.string() + split}) {
    const fs::path store = pairs.parent_path() / "h.h5";
    ASSERT_EQ(testing::RunDepthHints(
                  "generate --restart " + inputs + " --out " + store.string() + kSmallJob, &output),
              0)
        << output;
    const HintStoreReader reader(store.string());
    ASSERT_EQ(reader.size(), 4u) << inputs;
    EXPECT_EQ(reader.record(1).id,
              (ImageId{"2000_01_01/2000_01_01_drive_0001_sync", 0, Side::kRight}));
    EXPECT_EQ(reader.source_root(), fs::absolute(kitti).string());
  }
  EXPECT_NE(testing::RunDepthHints("generate --kitti-root " + kitti.string() + split +
                                       " --sides left --out " + (pairs / "h.h5").string(),
                                   &output),
            0);
  EXPECT_NE(output.find("a split list names the side of every image itself"), std::string::npos)
      << output;
}

TEST(Manifest, ChoosesExactlyOneSourceOfImages) {
  const fs::path pairs = SamplePairs("manifest_options", 1);
  const fs::path manifest = pairs / "pairs.csv";
  std::ofstream(manifest) << "id,left,right\na,left_0.png,right_0.png\n";
  const std::string out = " --out " + (pairs / "h.h5").string();
  std::string output;
  for (const auto& [args, problem] : std::vector<std::pair<std::string, std::string>>{
           {"--manifest " + manifest.string() + " --kitti-root " + pairs.string(), "excludes"},
           {"--layout kitti-2015", "--layout and --root go together"},
           {"--layout nowhere --root " + pairs.string(), "nowhere"},
           {"--kitti-root " + pairs.string(), "needs --split"},
           {"--manifest " + manifest.string() + " --split " + manifest.string(),
            "--split goes with --kitti-root"},
           {"--manifest " + manifest.string() + " --native --size 64x32", "excludes"},
           {"--layout middlebury-2014 --root " + pairs.string(), "holds no Middlebury 2014 scene"},
           {"--manifest " + (pairs / "absent.csv").string(), "absent.csv"}}) {
    EXPECT_NE(testing::RunDepthHints("generate --quiet " + args + out, &output), 0) << args;
    EXPECT_NE(output.find(problem), std::string::npos) << args << ":\n" << output;
  }
  EXPECT_FALSE(fs::exists(pairs / "h.h5"));
}

}  // namespace
}  // namespace depth_hints
