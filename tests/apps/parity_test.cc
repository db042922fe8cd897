// Parity with the reference implementation's hints on real KITTI frames, for each hole rule.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>

#include "cli_support.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

// Pixel counts of our exported hints against the reference's, over all images.
struct Agreement {
  int images = 0;
  double pixels = 0;
  double agree = 0;            // both without a hint, or both with the same float32 bits
  double both = 0, equal = 0;  // both with a hint; of those, bit-equal
  double reference_only = 0, ours_only = 0;
  double reference_filled = 0, ours_filled = 0;
  int identical_files = 0;  // .npy files byte for byte the reference's (what sha256sum compares)
};

std::string FileBytes(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), {}};
}

// generate (with `holes`) + export of the 22 shared reference images, compared with the
// reference's .npy files.
Agreement CompareWithReference(const std::string& holes) {
  const fs::path reference = testing::SharedDir() / "reference_hints";
  const fs::path dir = testing::MakeScratchDir("parity-" + holes);
  std::string output;
  Agreement agreement;
  EXPECT_EQ(testing::RunDepthHints("generate --quiet --holes " + holes + " --kitti-root " +
                                       (testing::SharedDir() / "data/kitti_raw").string() +
                                       " --split " + (reference / "files.txt").string() +
                                       " --out " + (dir / "hints.h5").string(),
                                   &output),
            0)
      << output;
  EXPECT_EQ(testing::RunDepthHints(
                "export --format npy " + (dir / "hints.h5").string() + " " + (dir / "npy").string(),
                &output),
            0)
      << output;
  std::ifstream files(reference / "files.txt");
  std::string sequence, side;
  int frame = 0;
  while (files >> sequence >> frame >> side) {
    char stem[16];
    std::snprintf(stem, sizeof(stem), "%010d", frame);
    const fs::path file =
        fs::path(sequence) / (side == "l" ? "image_02" : "image_03") / (std::string(stem) + ".npy");
    agreement.identical_files += FileBytes(reference / file) == FileBytes(dir / "npy" / file);
    const cv::Mat theirs = testing::ReadNpyFloat(reference / file, 320, 1024);
    const cv::Mat ours = testing::ReadNpyFloat(dir / "npy" / file, 320, 1024);
    for (int y = 0; y < 320; ++y) {
      for (int x = 0; x < 1024; ++x) {
        const float a = theirs.at<float>(y, x), b = ours.at<float>(y, x);
        const bool has_a = a > 0, has_b = b > 0;
        const bool same = has_a && has_b && std::memcmp(&a, &b, sizeof(float)) == 0;
        agreement.reference_filled += has_a;
        agreement.ours_filled += has_b;
        agreement.both += has_a && has_b;
        agreement.equal += same;
        agreement.reference_only += has_a && !has_b;
        agreement.ours_only += has_b && !has_a;
        agreement.agree += same || (!has_a && !has_b);
      }
    }
    ++agreement.images;
  }
  agreement.pixels = agreement.images * 327680.0;
  std::printf(
      "parity --holes %s: %.4f%% of all pixels agree, %.4f%% bit-equal where both have a hint; "
      "only the reference has a hint at %.0f pixels, only we at %.0f; coverage ours %.4f, "
      "reference %.4f; %d of %d files byte for byte the reference's\n",
      holes.c_str(), 100 * agreement.agree / agreement.pixels,
      100 * agreement.equal / agreement.both, agreement.reference_only, agreement.ours_only,
      agreement.ours_filled / agreement.pixels, agreement.reference_filled / agreement.pixels,
      agreement.identical_files, agreement.images);
  return agreement;
}

// The default: hole candidates compete as in the reference, so that hint and no hint, and the
// value, are the reference's on (nearly) every pixel.
TEST(Parity, ReferenceRuleEqualsTheReferenceHintsOnAllPixels) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const Agreement agreement = CompareWithReference("reference");
  ASSERT_EQ(agreement.images, 22);
  EXPECT_GE(agreement.agree / agreement.pixels, 0.999);
  EXPECT_GE(agreement.equal / agreement.both, 0.999);
  // The files themselves, holes' sign of zero included (-0.0 where the winner had no disparity).
  EXPECT_EQ(agreement.identical_files, 22);
}

// Holes never winning: every reference hint is there with the reference's value (nearly
// always), and more pixels have one.
TEST(Parity, NeverWinRuleKeepsEveryReferenceHintAndFillsMore) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const Agreement agreement = CompareWithReference("never-win");
  ASSERT_EQ(agreement.images, 22);
  EXPECT_EQ(agreement.reference_only, 0);
  EXPECT_GE(agreement.equal / agreement.both, 0.995);
  EXPECT_GT(agreement.ours_filled, agreement.reference_filled);
}

}  // namespace
}  // namespace depth_hints
