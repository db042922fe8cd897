// Pictures for papers: picture's units, fixed colour range, colour maps, no title, two stores
// compared on one scale, the hint's error at the ground truth's points where the image has any;
// and inspect's page with evaluate's table.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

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
  EXPECT_EQ(output.find("ground"), std::string::npos) << "the sample has no LiDAR: no word of it";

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
  EXPECT_EQ(picture(" --no-hint-colour pink", "bad").first, 1);
  EXPECT_NE(output.find("not black, white, gray or #rrggbb"), std::string::npos) << output;

  // Pure green is in no colour map: where it appears, it marks the pixels without a hint.
  const auto green_pixels = [](const cv::Mat& image) {
    cv::Mat green;
    cv::inRange(image, cv::Scalar(0, 255, 0), cv::Scalar(0, 255, 0), green);
    return cv::countNonZero(green);
  };
  const auto [marked_status, marked] = picture(" --no-hint-colour '#00ff00'", "marked");
  ASSERT_EQ(marked_status, 0) << output;
  EXPECT_EQ(green_pixels(plain), 0);
  EXPECT_GT(green_pixels(marked), 0) << "the sample's hints have holes";
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
}

// A store of one shared KITTI frame that has a Velodyne scan, in DIR/hints.h5.
fs::path SharedFrameStore(const fs::path& dir) {
  std::ofstream(dir / "split.txt") << "2011_09_26/2011_09_26_drive_0001_sync 0 l\n";
  std::string output;
  const std::string kitti = (testing::SharedDir() / "data/kitti_raw").string();
  EXPECT_EQ(testing::RunDepthHints("generate --quiet --sweep 1x64,3x64 --kitti-root " + kitti +
                                       " --split " + (dir / "split.txt").string() + " --out " +
                                       (dir / "hints.h5").string(),
                                   &output),
            0)
      << output;
  return dir / "hints.h5";
}

TEST(Picture, AKittiFrameWithAVelodyneScanShowsTheHintsErrorAtItsPoints) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path dir = testing::MakeScratchDir("picture_lidar");
  const std::string picture = "picture " + SharedFrameStore(dir).string() + " --out ";
  std::string output;
  ASSERT_EQ(testing::RunDepthHints(picture + (dir / "with.png").string(), &output), 0) << output;
  EXPECT_NE(output.find("with its error at the ground truth's points"), std::string::npos)
      << output;
  ASSERT_EQ(
      testing::RunDepthHints(picture + (dir / "without.png").string() + " --no-truth", &output), 0)
      << output;
  const cv::Mat with = cv::imread((dir / "with.png").string());
  const cv::Mat without = cv::imread((dir / "without.png").string());
  // The overlay: its caption, the input behind the points and its colour bar.
  EXPECT_EQ(with.rows - without.rows, 26 + 320 + 44);
}

std::string ReadText(const fs::path& path) {
  std::ifstream file(path);
  return {std::istreambuf_iterator<char>(file), {}};
}

TEST(Picture, TheInspectPageShowsEvaluatesScoresWhereThereIsTruth) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path dir = testing::MakeScratchDir("inspect_evaluate");
  const fs::path store = SharedFrameStore(dir);
  std::string output;
  ASSERT_EQ(testing::RunDepthHints("evaluate --quiet " + store.string(), &output), 0) << output;
  // evaluate's overall line: "overall  fused  1  <coverage>  <abs_rel> ..."
  std::istringstream overall(output.substr(output.rfind("overall")));
  std::string word, source, images, coverage, abs_rel;
  overall >> word >> source >> images >> coverage >> abs_rel;
  ASSERT_EQ(source, "fused") << output;
  ASSERT_EQ(testing::RunDepthHints("inspect --quiet " + store.string() + " --pictures " +
                                       (dir / "page").string() + " --evaluate",
                                   &output),
            0)
      << output;
  const std::string page = ReadText(dir / "page" / "index.html");
  EXPECT_NE(page.find("Accuracy against LiDAR"), std::string::npos);
  EXPECT_NE(page.find("<td class=\"n\">" + coverage + "</td><td class=\"n\">" + abs_rel + "</td>"),
            std::string::npos)
      << "evaluate's coverage " << coverage << " and abs rel " << abs_rel << " not on the page";

  // Without truth the table says nothing was scored; without --evaluate there is none.
  ASSERT_TRUE(testing::MakeSampleTree(dir / "kitti", 1));
  const fs::path sample = SampleStore(dir, "sample", "256x80");
  ASSERT_EQ(testing::RunDepthHints("inspect --quiet " + sample.string() + " --pictures " +
                                       (dir / "sample_page").string() + " --evaluate",
                                   &output),
            0)
      << output;
  EXPECT_NE(ReadText(dir / "sample_page" / "index.html").find("nothing was scored"),
            std::string::npos);
  ASSERT_EQ(testing::RunDepthHints("inspect --quiet " + sample.string() + " --pictures " +
                                       (dir / "plain_page").string(),
                                   &output),
            0)
      << output;
  EXPECT_EQ(ReadText(dir / "plain_page" / "index.html").find("Accuracy against"),
            std::string::npos);
  EXPECT_EQ(testing::RunDepthHints("inspect --quiet " + sample.string() + " --evaluate", &output),
            1)
      << "--evaluate needs --pictures";
}

}  // namespace
}  // namespace depth_hints
