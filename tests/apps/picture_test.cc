// picture for papers: units, a fixed colour range, colour maps, no title, two stores compared on
// one scale, and the hint's error at the ground truth's points where the image has any.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "cli_support.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

// A store of the synthetic sample (2 frames) at `size`, in DIR/<name>.h5.
fs::path SampleStore(const fs::path& dir, const std::string& name, const std::string& size) {
  std::string output;
  const fs::path store = dir / (name + ".h5");
  EXPECT_EQ(testing::RunDepthHints("generate" + testing::SampleInputs(dir / "kitti") +
                                       " --quiet --sweep 1x32,3x32 --size " + size + " --out " +
                                       store.string(),
                                   &output),
            0)
      << output;
  return store;
}

TEST(Picture, UnitsRangeColourMapTitleAndComparisonShapeThePicture) {
  const fs::path dir = testing::MakeScratchDir("picture_styles");
  ASSERT_TRUE(testing::MakeSampleTree(dir / "kitti", 2));
  const fs::path store = SampleStore(dir, "a", "256x80");
  const fs::path other = SampleStore(dir, "b", "256x80");
  const fs::path smaller = SampleStore(dir, "c", "128x40");
  std::string output;
  const auto picture = [&](const std::string& options, const std::string& name) {
    const fs::path out = dir / (name + ".png");
    const int status = testing::RunDepthHints(
        "picture " + store.string() + " --out " + out.string() + options, &output);
    return std::make_pair(status, cv::imread(out.string()));
  };
  const auto [plain_status, plain] = picture("", "plain");
  ASSERT_EQ(plain_status, 0) << output;
  EXPECT_EQ(plain.cols, 768);  // 256 px enlarged 3 times
  EXPECT_EQ(output.find("ground truth"), std::string::npos) << "the sample has no LiDAR";

  const auto [depth_status, depth] =
      picture(" --units depth --range 1:60 --colormap turbo --no-title", "depth");
  ASSERT_EQ(depth_status, 0) << output;
  EXPECT_EQ(plain.rows - depth.rows, 34) << "the title line is gone";
  EXPECT_GT(cv::norm(plain(cv::Rect(0, 400, 768, 100)), depth(cv::Rect(0, 366, 768, 100))), 0)
      << "other units and colours draw another map";

  const auto [compare_status, compared] = picture(" --compare " + other.string(), "compared");
  ASSERT_EQ(compare_status, 0) << output;
  EXPECT_EQ(compared.rows - plain.rows, 80 * 3 + 26) << "a second map and its caption";

  EXPECT_EQ(picture(" --compare " + smaller.string(), "bad").first, 1);
  EXPECT_NE(output.find(smaller.string() + " holds hints of another size"), std::string::npos)
      << output;
  EXPECT_EQ(picture(" --range 5:2", "bad").first, 1);
  EXPECT_NE(output.find("'5:2' is not LOW:HIGH"), std::string::npos) << output;
  EXPECT_EQ(picture(" --units metres", "bad").first, 1);
  EXPECT_EQ(picture(" --colormap rainbow", "bad").first, 1);
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
}

TEST(Picture, AKittiFrameWithAVelodyneScanShowsTheHintsErrorAtItsPoints) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path dir = testing::MakeScratchDir("picture_lidar");
  std::ofstream(dir / "split.txt") << "2011_09_26/2011_09_26_drive_0001_sync 0 l\n";
  std::string output;
  const std::string kitti = (testing::SharedDir() / "data/kitti_raw").string();
  ASSERT_EQ(testing::RunDepthHints("generate --quiet --sweep 1x64,3x64 --kitti-root " + kitti +
                                       " --split " + (dir / "split.txt").string() + " --out " +
                                       (dir / "hints.h5").string(),
                                   &output),
            0)
      << output;
  const std::string picture = "picture " + (dir / "hints.h5").string() + " --out ";
  ASSERT_EQ(testing::RunDepthHints(picture + (dir / "with.png").string(), &output), 0) << output;
  EXPECT_NE(output.find("with its error at the ground truth's points"), std::string::npos)
      << output;
  ASSERT_EQ(testing::RunDepthHints(picture + (dir / "without.png").string() + " --no-truth",
                                   &output),
            0)
      << output;
  const cv::Mat with = cv::imread((dir / "with.png").string());
  const cv::Mat without = cv::imread((dir / "without.png").string());
  // The overlay: its caption, the input behind the points and its colour bar.
  EXPECT_EQ(with.rows - without.rows, 26 + 320 + 44);
}

}  // namespace
}  // namespace depth_hints
