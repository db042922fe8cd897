// Half a dataset: a KITTI tree with only some of a split's frames, or none of them (wrong root).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

using testing::kSmallJob;

fs::path Frame(const fs::path& root, int frame, const char* camera) {
  char stem[16];
  std::snprintf(stem, sizeof(stem), "%010d", frame);
  return root / "2000_01_01/2000_01_01_drive_0001_sync" / camera / "data" /
         (std::string(stem) + ".png");
}

std::string ReadText(const fs::path& path) {
  std::ifstream file(path);
  return std::string((std::istreambuf_iterator<char>(file)), {});
}

TEST(HalfDataset, NoImageFoundExitsOneSuggestsTheRootAndWritesNothing) {
  const fs::path root = testing::MakeScratchDir("half_none");
  const fs::path kitti = root / "kitti";
  ASSERT_TRUE(testing::MakeSampleTree(kitti, 2));
  const fs::path store = root / "hints.h5";
  const std::string job =
      "generate --split " + (kitti / "split.txt").string() + " --out " + store.string() + kSmallJob;
  std::string output;
  // One level too deep: none of the split's images is there.
  EXPECT_EQ(
      testing::RunDepthHints(job + " --kitti-root " + (kitti / "2000_01_01").string(), &output), 1)
      << output;
  EXPECT_NE(output.find("nothing was written at " + store.string()), std::string::npos) << output;
  EXPECT_NE(output.find("did you mean --kitti-root " + kitti.string() + "?"), std::string::npos)
      << output;
  for (const char* suffix : {"", ".journal", ".partial"}) {
    EXPECT_FALSE(fs::exists(store.string() + suffix)) << suffix;
  }
  EXPECT_FALSE(fs::exists(root / "hints.summary.json"));
  // Nothing blocks the right run.
  EXPECT_EQ(testing::RunDepthHints(job + " --kitti-root " + kitti.string(), &output), 0) << output;
  EXPECT_NE(output.find("4 of 4 images done, 0 failed"), std::string::npos) << output;
}

TEST(HalfDataset, SplitIntersectKeepsThePresentLinesAsTheyAreInOrder) {
  const fs::path root = testing::MakeScratchDir("half_intersect");
  ASSERT_TRUE(testing::MakeSampleTree(root, 3));
  fs::remove(Frame(root, 1, "image_03"));  // frame 1 lacks its right image: both its lines go
  const fs::path split = root / "unpadded.txt";
  std::ofstream(split) << "2000_01_01/2000_01_01_drive_0001_sync 2 r\n"
                          "2000_01_01/2000_01_01_drive_0001_sync 1 l\n"
                          "2000_01_01/2000_01_01_drive_0001_sync 0000000000 l\n"
                          "2000_01_01/2000_01_01_drive_0001_sync 1 r\n"
                          "2000_01_01/2000_01_01_drive_0001_sync 7 l\n";
  const fs::path out = root / "present.txt";
  std::string output;
  ASSERT_EQ(testing::RunDepthHints("split --kitti-root " + root.string() + " --intersect " +
                                       split.string() + " --out " + out.string(),
                                   &output),
            0)
      << output;
  EXPECT_EQ(ReadText(out),
            "2000_01_01/2000_01_01_drive_0001_sync 2 r\n"
            "2000_01_01/2000_01_01_drive_0001_sync 0000000000 l\n");
  EXPECT_NE(output.find("2 of the 5 lines of " + split.string() + " kept"), std::string::npos)
      << output;
  EXPECT_NE(output.find("3 dropped"), std::string::npos) << output;
}

TEST(HalfDataset, RerunAfterTheImagesArriveSaysRetryFailedMakesThem) {
  const fs::path root = testing::MakeScratchDir("half_arrive");
  const fs::path kitti = root / "kitti";
  ASSERT_TRUE(testing::MakeSampleTree(kitti, 3));
  const fs::path aside = root / "aside.png";
  fs::rename(Frame(kitti, 1, "image_02"), aside);
  const std::string job = "generate" + testing::SampleInputs(kitti) + " --out " +
                          (root / "hints.h5").string() + kSmallJob;
  std::string output;
  ASSERT_EQ(testing::RunDepthHints(job, &output), 3) << output;
  fs::rename(aside, Frame(kitti, 1, "image_02"));
  ASSERT_EQ(testing::RunDepthHints(job, &output), 3) << output;
  EXPECT_NE(output.find("2 of its 2 failed images can be made now: --retry-failed makes them"),
            std::string::npos)
      << output;
  EXPECT_EQ(output.find("--restart"), std::string::npos) << output;
  // The kept store was not made by this run: no speed of 0 images/s, nor its failures as "made".
  EXPECT_EQ(output.find("  speed "), std::string::npos) << output;
  ASSERT_EQ(testing::RunDepthHints(job + " --retry-failed", &output), 0) << output;
  EXPECT_NE(output.find("6 of 6 images done, 0 failed (4 done by an earlier run)"),
            std::string::npos)
      << output;
}

TEST(HalfDataset, SpeedCountsOnlyTheImagesMade) {
  const fs::path root = testing::MakeScratchDir("half_speed");
  const fs::path kitti = root / "kitti";
  ASSERT_TRUE(testing::MakeSampleTree(kitti, 4));
  for (int frame : {1, 2, 3}) fs::remove(Frame(kitti, frame, "image_02"));
  std::string output;
  ASSERT_EQ(testing::RunDepthHints("generate" + testing::SampleInputs(kitti) + " --out " +
                                       (root / "hints.h5").string() + kSmallJob,
                                   &output),
            3)
      << output;
  EXPECT_NE(output.find("2 of 8 images done, 6 failed"), std::string::npos) << output;
  EXPECT_NE(output.find("(the 2 images this run finished, made or failed, in "), std::string::npos)
      << output;
  EXPECT_NE(output.find("not the 6 whose images are missing or unreadable"), std::string::npos)
      << output;
  const auto summary = nlohmann::json::parse(ReadText(root / "hints.summary.json"));
  EXPECT_EQ(summary["images_unread"], 6);
  EXPECT_NEAR(summary["images_per_second"].get<double>(), 2 / summary["run_seconds"].get<double>(),
              1e-6);
}

// The store size per image --check estimates from does not grow with the rows that failed.
TEST(HalfDataset, TheSpeedRecordsStoreSizeIsPerImageMade) {
  const fs::path root = testing::MakeScratchDir("half_size");
  const fs::path kitti = root / "kitti";
  ASSERT_TRUE(testing::MakeSampleTree(kitti, 12));
  const auto bytes_per_image = [&](const std::string& name, int status) {
    std::string output;
    EXPECT_EQ(testing::RunShell("XDG_CACHE_HOME=" + (root / name).string() + " " +
                                    testing::DepthHintsBinary() + " generate" +
                                    testing::SampleInputs(kitti) + " --out " +
                                    (root / (name + ".h5")).string() + kSmallJob,
                                &output),
              status)
        << output;
    return nlohmann::json::parse(ReadText(root / name / "depth-hints/generate_speed.json"))
        .at("store_bytes_per_image")
        .get<double>();
  };
  const double whole = bytes_per_image("whole", 0);
  for (int frame = 2; frame < 12; ++frame) fs::remove(Frame(kitti, frame, "image_02"));
  const double part = bytes_per_image("part", 3);  // 4 of 24 images
  EXPECT_NEAR(part / whole, 1.0, 0.15) << part << " vs " << whole;
}

}  // namespace
}  // namespace depth_hints
