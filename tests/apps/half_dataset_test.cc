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

TEST(HalfDataset, SplitIntersectWithImageExtCountsTheChosenCopies) {
  const fs::path root = testing::MakeScratchDir("half_intersect_ext");
  ASSERT_TRUE(testing::MakeSampleTree(root, 2));
  for (const char* camera : {"image_02", "image_03"}) {  // frame 0 also as .jpg
    fs::path jpg = Frame(root, 0, camera);
    fs::copy_file(Frame(root, 0, camera), jpg.replace_extension(".jpg"));
  }
  const fs::path split = root / "split.txt";
  std::ofstream(split) << "2000_01_01/2000_01_01_drive_0001_sync 0 l\n"
                          "2000_01_01/2000_01_01_drive_0001_sync 1 l\n";
  std::string output;
  const auto intersect = [&](const std::string& options) {
    const fs::path out = root / "present.txt";
    fs::remove(out);
    EXPECT_EQ(testing::RunDepthHints("split --kitti-root " + root.string() + " --intersect " +
                                         split.string() + " --out " + out.string() + options,
                                     &output),
              0)
        << output;
    return ReadText(out);
  };
  // auto: frame 0 has both copies, which generate refuses to choose between.
  EXPECT_EQ(intersect(""), "2000_01_01/2000_01_01_drive_0001_sync 1 l\n");
  EXPECT_EQ(intersect(" --image-ext png"),
            "2000_01_01/2000_01_01_drive_0001_sync 0 l\n"
            "2000_01_01/2000_01_01_drive_0001_sync 1 l\n");
  EXPECT_EQ(intersect(" --image-ext jpg"), "2000_01_01/2000_01_01_drive_0001_sync 0 l\n");
  EXPECT_NE(testing::RunDepthHints("split --kitti-root " + root.string() + " --out " +
                                       (root / "all.txt").string() + " --image-ext jpg",
                                   &output),
            0)
      << "--image-ext only chooses among the lines of --intersect";
  EXPECT_NE(output.find("--intersect"), std::string::npos) << output;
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

// --skip-missing: a store of the present frames, the lines left out listed beside it as the
// split has them; a rerun keeps both.
TEST(HalfDataset, SkipMissingMakesAStoreOfThePresentFramesAndListsTheRest) {
  const fs::path root = testing::MakeScratchDir("half_skip");
  const fs::path kitti = root / "kitti";
  ASSERT_TRUE(testing::MakeSampleTree(kitti, 3));
  fs::remove(Frame(kitti, 1, "image_02"));  // both lines of frame 1 are left out
  const fs::path store = root / "hints.h5";
  const std::string job = "generate" + testing::SampleInputs(kitti) + " --out " + store.string() +
                          kSmallJob + " --skip-missing";
  std::string output;
  ASSERT_EQ(testing::RunDepthHints(job + " --check", &output), 0) << output;
  EXPECT_NE(output.find("4 of 4 images present"), std::string::npos) << output;
  EXPECT_NE(output.find("--skip-missing leaves out 2 lines"), std::string::npos) << output;
  ASSERT_EQ(testing::RunDepthHints(job, &output), 0) << output;
  EXPECT_NE(output.find("4 of 4 images done, 0 failed"), std::string::npos) << output;
  const fs::path skipped = root / "hints.skipped.txt";
  EXPECT_NE(output.find("2 lines left out by --skip-missing (their images are not there), listed "
                        "in " +
                        skipped.string()),
            std::string::npos)
      << output;
  std::string expected;
  std::ifstream split(kitti / "split.txt");
  for (std::string line; std::getline(split, line);) {
    if (line.find(" 1 ") != std::string::npos) expected += line + '\n';
  }
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(ReadText(skipped), expected);
  const auto summary = nlohmann::json::parse(ReadText(root / "hints.summary.json"));
  EXPECT_EQ(summary["images_total"], 4);
  EXPECT_EQ(summary["lines_skipped"], 2);
  EXPECT_EQ(summary["skipped_list"], skipped.string());
  ASSERT_EQ(testing::RunDepthHints("verify " + store.string(), &output), 0) << output;
  ASSERT_EQ(testing::RunDepthHints(job, &output), 0) << output;
  EXPECT_NE(output.find("was already complete"), std::string::npos) << output;
  EXPECT_EQ(ReadText(skipped), expected);
  // A list that another run wrote there is kept; the job refuses before making anything.
  const fs::path other = root / "other.h5";
  std::ofstream(root / "other.skipped.txt") << "notes of mine\n";
  EXPECT_EQ(testing::RunDepthHints("generate" + testing::SampleInputs(kitti) + " --out " +
                                       other.string() + kSmallJob + " --skip-missing",
                                   &output),
            1)
      << output;
  EXPECT_NE(output.find((root / "other.skipped.txt").string()), std::string::npos) << output;
  EXPECT_EQ(ReadText(root / "other.skipped.txt"), "notes of mine\n");
  EXPECT_FALSE(fs::exists(other));
}

// Only frames that are not there are left out: an image that is there but cannot be read still
// fails its row; with none there at all the run is refused as a wrong root.
TEST(HalfDataset, SkipMissingLeavesOutOnlyAbsentFrames) {
  const fs::path root = testing::MakeScratchDir("half_skip_unreadable");
  const fs::path kitti = root / "kitti";
  ASSERT_TRUE(testing::MakeSampleTree(kitti, 3));
  fs::remove(Frame(kitti, 1, "image_02"));
  std::ofstream(Frame(kitti, 2, "image_03"), std::ios::trunc) << "half a download";
  std::string output;
  EXPECT_EQ(testing::RunDepthHints("generate" + testing::SampleInputs(kitti) + " --out " +
                                       (root / "hints.h5").string() + kSmallJob + " --skip-missing",
                                   &output),
            3)
      << output;
  EXPECT_NE(output.find("2 of 4 images done, 2 failed"), std::string::npos) << output;
  EXPECT_NE(output.find("2 lines left out by --skip-missing"), std::string::npos) << output;
  EXPECT_NE(output.find("failed: 2000_01_01/2000_01_01_drive_0001_sync 2 l: " +
                        Frame(kitti, 2, "image_03").string()),
            std::string::npos)
      << output;
  EXPECT_EQ(testing::RunDepthHints("generate --kitti-root " + (kitti / "2000_01_01").string() +
                                       " --split " + (kitti / "split.txt").string() + " --out " +
                                       (root / "none.h5").string() + kSmallJob + " --skip-missing",
                                   &output),
            1)
      << output;
  EXPECT_NE(output.find("did you mean --kitti-root " + kitti.string() + "?"), std::string::npos)
      << output;
  EXPECT_FALSE(fs::exists(root / "none.skipped.txt"));
}

// Shards of one split must agree on their rows: --skip-missing, decided per run, is refused.
TEST(HalfDataset, SkipMissingWithAShardIsRefusedWithTheWayToDoIt) {
  const fs::path root = testing::MakeScratchDir("half_skip_shard");
  ASSERT_TRUE(testing::MakeSampleTree(root / "kitti", 2));
  std::string output;
  EXPECT_EQ(testing::RunDepthHints("generate" + testing::SampleInputs(root / "kitti") + " --out " +
                                       (root / "hints.h5").string() + kSmallJob +
                                       " --skip-missing --shard 0/2",
                                   &output),
            1)
      << output;
  EXPECT_NE(output.find("split --kitti-root ROOT --intersect SPLIT"), std::string::npos) << output;
}

}  // namespace
}  // namespace depth_hints
