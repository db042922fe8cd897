// The evaluate command on a store of the shared KITTI frames: the Eigen-protocol LiDAR scores of
// the fused hints, each sweep setting and the reference's hints; bad inputs named, others scored.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;
using testing::RunDepthHints;
using testing::SharedDir;

const char kDrive0001[] = "2011_09_26/2011_09_26_drive_0001_sync";

class EvaluateCommand : public ::testing::Test {
 protected:
  // One store of the 32 shared images (22 with a Velodyne scan; the split command lists the same
  // images as data_manifests/kitti_raw_shared.txt) for all tests here.
  static void SetUpTestSuite() {
    if (!testing::HasSharedDir()) return;
    const fs::path dir = testing::MakeScratchDir("evaluate");
    const std::string root = (SharedDir() / "data/kitti_raw").string();
    store_ = new fs::path(dir / "shared.h5");
    std::string output;
    ASSERT_EQ(RunDepthHints("split --kitti-root " + root + " --out " + (dir / "split.txt").string(),
                            &output),
              0)
        << output;
    ASSERT_EQ(RunDepthHints("generate --quiet --kitti-root " + root + " --split " +
                                (dir / "split.txt").string() + " --out " + store_->string(),
                            &output),
              0)
        << output;
  }
  static void TearDownTestSuite() {
    delete store_;
    store_ = nullptr;
  }
  void SetUp() override { DEPTH_HINTS_REQUIRE_SHARED(); }

  static nlohmann::json Summary(const nlohmann::json& list, const std::string& group,
                                const std::string& source) {
    for (const nlohmann::json& entry : list) {
      if (entry["group"] == group && entry["source"] == source) return entry;
    }
    ADD_FAILURE() << "no summary for " << group << " / " << source;
    return {};
  }

  static fs::path* store_;
};

fs::path* EvaluateCommand::store_ = nullptr;

// The store is made with the default hole rule, the reference's, so that its hints are the
// reference's: coverage 0.934, abs rel 0.076 over the 22 images (with --holes never-win: 0.960 at
// 0.0825). Drive 0005's one frame has a specular road the matchers get wrong. Single settings
// cover 77-93% of the LiDAR pixels at abs rel 0.075-0.083.
TEST_F(EvaluateCommand, ScoresFusedHintsEachSettingAndTheReference) {
  std::string output;
  ASSERT_EQ(RunDepthHints("evaluate " + store_->string() +
                              " --quiet --per-setting --json --reference-hints " +
                              (SharedDir() / "reference_hints").string(),
                          &output),
            0)
      << output;
  const nlohmann::json json = nlohmann::json::parse(output);
  const std::vector<std::string> sources = json["sources"];
  ASSERT_EQ(sources.size(), 10u);
  EXPECT_EQ(sources.front(), "fused");
  EXPECT_EQ(sources[5], "2x64=3x64");
  EXPECT_EQ(sources.back(), "reference");

  size_t no_ground_truth = 0;
  for (const nlohmann::json& image : json["images"]) no_ground_truth += image["outcome"] == "no GT";
  EXPECT_EQ(no_ground_truth, 10u);  // drive 0023 has no scans

  const nlohmann::json fused = Summary(json["overall"], "overall", "fused");
  EXPECT_EQ(fused["images"], 22);
  EXPECT_GT(fused["coverage"].get<double>(), 0.92);
  EXPECT_LT(fused["coverage"].get<double>(), 0.95);
  EXPECT_GT(fused["abs_rel"].get<double>(), 0.06);
  EXPECT_LT(fused["abs_rel"].get<double>(), 0.10);
  EXPECT_GT(fused["a1"].get<double>(), 0.92);
  EXPECT_GT(fused["a3"].get<double>(), 0.98);
  EXPECT_GT(fused["rmse"].get<double>(), 3.0);
  EXPECT_LT(fused["rmse"].get<double>(), 5.0);
  EXPECT_GT(fused["d1"].get<double>(), 0.07);
  EXPECT_LT(fused["d1"].get<double>(), 0.14);
  const nlohmann::json drive = Summary(json["sequences"], kDrive0001, "fused");
  EXPECT_LT(drive["abs_rel"].get<double>(), 0.075);
  EXPECT_GT(drive["a1"].get<double>(), 0.95);

  for (size_t source = 1; source + 1 < sources.size(); ++source) {
    const nlohmann::json single = Summary(json["overall"], "overall", sources[source]);
    EXPECT_GT(fused["coverage"].get<double>(), single["coverage"].get<double>()) << sources[source];
    EXPECT_LT(std::abs(fused["abs_rel"].get<double>() - single["abs_rel"].get<double>()), 0.02)
        << sources[source];
  }
  // Under the reference hole rule our hints are the reference's: the same pixels, the same scores.
  // The store's depth is made from disparity and the reference's from its float32 .npy, so the
  // metres differ in the last float32 bit (abs rel by ~4e-9); the coverage must match exactly,
  // and Parity.* checks the depth bit for bit.
  const nlohmann::json reference = Summary(json["overall"], "overall", "reference");
  EXPECT_NEAR(fused["abs_rel"].get<double>(), reference["abs_rel"].get<double>(), 1e-6);
  EXPECT_NEAR(fused["coverage"].get<double>(), reference["coverage"].get<double>(), 1e-9);
}

TEST_F(EvaluateCommand, TextAndCsvAreStableAcrossRuns) {
  std::string first, second, csv;
  ASSERT_EQ(RunDepthHints("evaluate --quiet " + store_->string(), &first), 0) << first;
  ASSERT_EQ(RunDepthHints("evaluate --quiet " + store_->string(), &second), 0);
  EXPECT_EQ(first, second);
  for (const char* needle : {"Per image", "Per sequence", "Overall", "no GT", "Garg crop",
                             "2011_09_26/2011_09_26_drive_0001_sync 5 r"}) {
    EXPECT_NE(first.find(needle), std::string::npos) << needle;
  }
  ASSERT_EQ(RunDepthHints("evaluate --quiet --csv " + store_->string(), &csv), 0);
  EXPECT_EQ(csv.rfind("level,group,source,outcome,", 0), 0u) << csv.substr(0, 200);
  EXPECT_NE(csv.find("\noverall,overall,fused,scored,22,"), std::string::npos);
}

TEST_F(EvaluateCommand, ABrokenScanFailsItsImagesOnlyAndIsNamed) {
  const fs::path root = testing::MakeScratchDir("evaluate_root");
  const fs::path shared = SharedDir() / "data/kitti_raw/2011_09_26";
  fs::create_directories(root / "2011_09_26");
  for (const char* name : {"calib_cam_to_cam.txt", "calib_velo_to_cam.txt"}) {
    fs::copy_file(shared / name, root / "2011_09_26" / name);
  }
  const fs::path scans = root / kDrive0001 / "velodyne_points/data";
  fs::create_directories(scans);
  fs::copy_file(shared / "2011_09_26_drive_0001_sync/velodyne_points/data/0000000004.bin",
                scans / "0000000004.bin");
  std::ofstream(scans / "0000000005.bin", std::ios::binary) << "truncated";
  std::string output;
  // stderr to a file (RunShell adds 2>&1 after the command, so group it in a subshell).
  EXPECT_EQ(testing::RunShell("(" + testing::DepthHintsBinary() +
                                  " evaluate --quiet --json --kitti-root " + root.string() + " " +
                                  store_->string() + " 2>" + (root / "errors.txt").string() + ")",
                              &output),
            3)
      << output;
  const nlohmann::json json = nlohmann::json::parse(output);
  EXPECT_EQ(Summary(json["overall"], "overall", "fused")["images"], 2);  // frame 4, l and r
  std::ifstream errors(root / "errors.txt");
  const std::string error_text((std::istreambuf_iterator<char>(errors)), {});
  EXPECT_NE(error_text.find((scans / "0000000005.bin").string()), std::string::npos) << error_text;
  EXPECT_NE(error_text.find("not a Velodyne scan"), std::string::npos) << error_text;
}

TEST_F(EvaluateCommand, BadOptionsAndInputsAreRefused) {
  std::string output;
  EXPECT_NE(RunDepthHints("evaluate --json --csv " + store_->string(), &output), 0);
  EXPECT_NE(RunDepthHints("evaluate /nonexistent/store.h5", &output), 0);
  EXPECT_NE(output.find("/nonexistent/store.h5"), std::string::npos) << output;
  EXPECT_NE(RunDepthHints("evaluate " + store_->string() + " --reference-hints /nonexistent/dir",
                          &output),
            0);
}

}  // namespace
}  // namespace depth_hints
