// generate --extra-candidates DIR: a disparity map per image fused with the sweep's candidates.
// A candidate that is the truth must make better hints than the sweep alone, win pixels under its
// own setting index, and a missing map fails its row alone, named.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "eval/disparity_ground_truth.h"
#include "pipeline/extra_candidate.h"
#include "store/hint_store_reader.h"
#include "store/store_attributes.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;
using testing::RunDepthHints;

// kSmallJob's sweep has 3 settings: the extra candidate's index.
constexpr int kSmallJobExtraSetting = 3;

// The sample's exact disparity maps (<sequence>/disparity_0X/<frame>.png) copied into the
// layout --extra-candidates reads (<sequence>/image_0X/<frame>.png).
std::vector<fs::path> CopySampleTruthAsCandidates(const fs::path& kitti, const fs::path& out) {
  std::vector<fs::path> copied;
  for (const auto& entry : fs::recursive_directory_iterator(kitti)) {
    const fs::path folder = entry.path().parent_path();
    const std::string name = folder.filename().string();
    if (!entry.is_regular_file() || name.rfind("disparity_0", 0) != 0) continue;
    const fs::path target = out / fs::relative(folder.parent_path(), kitti) /
                            ("image_" + name.substr(name.size() - 2)) / entry.path().filename();
    fs::create_directories(target.parent_path());
    fs::copy_file(entry.path(), target);
    copied.push_back(target);
  }
  return copied;
}

struct TruthScore {
  double epe = 0;           // mean |hint - truth| over pixels with both, at the source size
  size_t extra_pixels = 0;  // pixels whose hint is the extra candidate's
};

TruthScore ScoreAgainstSampleTruth(const fs::path& store_path, const fs::path& kitti) {
  const HintStoreReader store(store_path.string());
  TruthScore score;
  double error_sum = 0;
  size_t pixels = 0;
  for (size_t row = 0; row < store.size(); ++row) {
    const ImageRecord& record = store.record(row);
    EXPECT_EQ(record.status, ImageStatus::kDone) << record.error;
    if (record.status != ImageStatus::kDone) continue;
    const std::string side = record.id.side == Side::kLeft ? "02" : "03";
    const cv::Mat truth = ReadKitti16BitPng((kitti / record.id.sequence / ("disparity_" + side) /
                                             (FrameFileStem(record.id.frame) + ".png"))
                                                .string());
    const cv::Mat hint = store.ReadDisparity(row, truth.size());
    for (int y = 0; y < truth.rows; ++y) {
      for (int x = 0; x < truth.cols; ++x) {
        if (hint.at<float>(y, x) <= 0 || truth.at<float>(y, x) <= 0) continue;
        error_sum += std::abs(hint.at<float>(y, x) - truth.at<float>(y, x));
        ++pixels;
      }
    }
    score.extra_pixels +=
        static_cast<size_t>(cv::countNonZero(store.ReadHint(row).setting == kSmallJobExtraSetting));
  }
  score.epe = pixels > 0 ? error_sum / static_cast<double>(pixels) : 0;
  return score;
}

// With --no-sweep the exact disparity is the only candidate: every hint is the candidate at the
// hint size (ExtraCandidateDisparity), under the extra candidate's setting.
// A sample tree of 2 frames (kitti), its exact disparity as candidates (candidates, the files
// in `copied`) and the generate command of both without --out (job).
class ExtraCandidatesOnSample : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = testing::MakeScratchDir(std::string("extra_candidates_") +
                                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
    kitti = dir / "kitti";
    ASSERT_TRUE(testing::MakeSampleTree(kitti, 2));
    candidates = dir / "truth";
    copied = CopySampleTruthAsCandidates(kitti, candidates);
    ASSERT_EQ(copied.size(), 4u);
    job = "generate" + testing::SampleInputs(kitti) + testing::kSmallJob;
  }

  fs::path dir, kitti, candidates;
  std::vector<fs::path> copied;
  std::string job;
  std::string output;
};

TEST_F(ExtraCandidatesOnSample, TheSyntheticTruthAloneWithNoSweepIsTheTruth) {
  EXPECT_EQ(RunDepthHints(job + " --no-sweep --out " + (dir / "x.h5").string(), &output), 1);
  EXPECT_NE(output.find("--no-sweep requires --extra-candidates"), std::string::npos) << output;
  EXPECT_EQ(RunDepthHints(job + " --extra-candidates " + candidates.string() +
                              " --holes cross-check --out " + (dir / "x.h5").string(),
                          &output),
            1);
  EXPECT_NE(output.find("the cross-check (--cross-check, --holes cross-check) fuses the sweep"),
            std::string::npos)
      << output;
  ASSERT_EQ(RunDepthHints(job + " --extra-candidates " + candidates.string() +
                              " --no-sweep --out " + (dir / "alone.h5").string(),
                          &output),
            0)
      << output;
  const HintStoreReader store((dir / "alone.h5").string());
  for (size_t row = 0; row < store.size(); ++row) {
    const ImageRecord& record = store.record(row);
    ASSERT_EQ(record.status, ImageStatus::kDone) << record.error;
    const cv::Mat candidate =
        ExtraCandidateDisparity(ExtraCandidatePath(candidates.string(), record.id),
                                {store.camera().width, store.camera().height});
    const FusedHint hint = store.ReadHint(row);
    ASSERT_GT(cv::countNonZero(candidate > 0), 0);
    EXPECT_EQ(cv::countNonZero((hint.disparity != candidate) & (candidate > 0)), 0) << row;
    EXPECT_EQ(cv::countNonZero((hint.disparity > 0) & (candidate <= 0)), 0) << row;
    EXPECT_EQ(cv::countNonZero((hint.setting != kSmallJobExtraSetting) & (hint.disparity > 0)), 0)
        << row;
  }
  EXPECT_TRUE(store.attributes().extra_candidates_only);
  EXPECT_EQ(RunDepthHints("verify " + (dir / "alone.h5").string(), &output), 0) << output;
}

TEST_F(ExtraCandidatesOnSample, TheSyntheticTruthAsCandidateLowersEpe) {
  ASSERT_EQ(RunDepthHints(job + " --out " + (dir / "sweep.h5").string(), &output), 0) << output;
  ASSERT_EQ(RunDepthHints(job + " --extra-candidates " + candidates.string() + " --out " +
                              (dir / "extra.h5").string(),
                          &output),
            0)
      << output;
  const TruthScore sweep = ScoreAgainstSampleTruth(dir / "sweep.h5", kitti);
  const TruthScore extra = ScoreAgainstSampleTruth(dir / "extra.h5", kitti);
  std::cout << "[ INFO     ] EPE against the exact disparity: sweep " << sweep.epe
            << " px, with the truth as extra candidate " << extra.epe << " px ("
            << extra.extra_pixels << " pixels won by it)\n";
  EXPECT_EQ(sweep.extra_pixels, 0u);
  EXPECT_GT(extra.extra_pixels, 0u);
  EXPECT_LT(extra.epe, 0.8 * sweep.epe);
  EXPECT_EQ(HintStoreReader((dir / "extra.h5").string()).attributes().extra_candidates,
            fs::absolute(candidates).lexically_normal().string());
  EXPECT_EQ(RunDepthHints("verify " + (dir / "extra.h5").string(), &output), 0) << output;
}

TEST_F(ExtraCandidatesOnSample, AMissingCandidateFailsItsRowAloneNamingTheFile) {
  fs::remove(copied[1]);
  EXPECT_EQ(RunDepthHints(job + " --extra-candidates " + candidates.string() + " --out " +
                              (dir / "extra.h5").string(),
                          &output),
            3)
      << output;
  const HintStoreReader store((dir / "extra.h5").string());
  size_t failed = 0;
  for (size_t row = 0; row < store.size(); ++row) {
    const ImageRecord& record = store.record(row);
    if (record.status != ImageStatus::kFailed) {
      EXPECT_EQ(record.status, ImageStatus::kDone);
      continue;
    }
    ++failed;
    const std::string missing = fs::path(copied[1]).replace_extension("").string();
    EXPECT_NE(record.error.find("missing extra candidate " + missing + ".png"), std::string::npos)
        << record.error;
  }
  EXPECT_EQ(failed, 1u);
}

// KITTI 2015's ground truth (disp_occ_0) as the candidate of the left images: lower D1.
TEST(ExtraCandidates, KittiGroundTruthAsCandidateLowersD1) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path root = testing::SharedDir() / "data" / "kitti2015";
  const fs::path dir = testing::MakeScratchDir("extra_candidates_kitti2015");
  const fs::path candidates = dir / "truth";
  size_t frames = 0;
  for (const auto& entry : fs::directory_iterator(root / "training" / "disp_occ_0")) {
    const fs::path target =
        candidates / "training" / entry.path().stem() / "image_02" / (FrameFileStem(0) + ".png");
    fs::create_directories(target.parent_path());
    fs::copy_file(entry.path(), target);
    ++frames;
  }
  ASSERT_GT(frames, 0u);
  const std::string job =
      "generate --quiet --layout kitti-2015 --native --sides left --root " + root.string();
  std::string output;
  ASSERT_EQ(RunDepthHints(job + " --out " + (dir / "sweep.h5").string(), &output), 0) << output;
  ASSERT_EQ(RunDepthHints(job + " --extra-candidates " + candidates.string() + " --out " +
                              (dir / "extra.h5").string(),
                          &output),
            0)
      << output;
  const auto overall = [&](const std::string& store) {
    std::string json;
    EXPECT_EQ(RunDepthHints("evaluate --json " + (dir / store).string() + " 2>/dev/null", &json), 0)
        << json;
    return nlohmann::json::parse(json.substr(json.find('{')))["overall"];
  };
  const nlohmann::json sweep = overall("sweep.h5"), extra = overall("extra.h5");
  std::cout << "[ INFO     ] KITTI 2015 D1: sweep " << sweep["bad"] << " (coverage "
            << sweep["coverage"] << "), with the ground truth as extra candidate " << extra["bad"]
            << " (coverage " << extra["coverage"] << ")\n";
  EXPECT_LT(extra["bad"].get<double>(), sweep["bad"].get<double>());
  EXPECT_GE(extra["coverage"].get<double>(), sweep["coverage"].get<double>());
}

}  // namespace
}  // namespace depth_hints
