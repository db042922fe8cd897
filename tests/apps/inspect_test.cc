// `depth-hints inspect` end to end: its numbers against the store read directly, its text, JSON
// and CSV, and its picture folder opened in headless Chromium.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "cli_support.h"
#include "store/hint_store_reader.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

const char kSequence[] = "2000_01_01/2000_01_01_drive_0001_sync";
constexpr int kBand = 48;  // the widest setting of the sweep below
const char kChromium[] = "/usr/bin/chromium";

class InspectTest : public ::testing::Test {
 protected:
  // A sample of 5 frames whose frame 2 has lost its right image: rows 4 and 5 fail.
  static void SetUpTestSuite() {
    root_ = new fs::path(testing::MakeScratchDir("inspect_sample"));
    ASSERT_TRUE(testing::MakeSampleTree(*root_, 5));
    std::string output;
    fs::remove(*root_ / kSequence / "image_03/data/0000000002.png");
    testing::RunDepthHints("generate" + testing::SampleInputs(*root_) + testing::kSmallJob +
                               " --out " + Store().string(),
                           &output);
    ASSERT_TRUE(fs::exists(Store())) << output;
  }
  static void TearDownTestSuite() { delete root_; }
  static fs::path Store() { return *root_ / "hints.h5"; }

  int Inspect(const std::string& args) {
    return testing::RunDepthHints("inspect --quiet " + Store().string() + " " + args, &output_);
  }

  static fs::path* root_;
  std::string output_;
};
fs::path* InspectTest::root_ = nullptr;

// Share of holes in a hint's blind band, computed here from the valid mask.
double BandHoleShare(const HintStoreReader& store, size_t row) {
  const cv::Mat valid = store.ReadValidMask(row);
  const int first = store.record(row).id.side == Side::kLeft ? 0 : valid.cols - kBand;
  const cv::Mat band = valid(cv::Rect(first, 0, kBand, valid.rows));
  return 1.0 - cv::countNonZero(band) / static_cast<double>(band.total());
}

TEST_F(InspectTest, JsonAgreesWithTheStoreReadDirectly) {
  ASSERT_EQ(Inspect("--json --worst 20"), 0) << output_;
  const nlohmann::json json = nlohmann::json::parse(output_);
  const HintStoreReader store(Store().string());
  double coverage_sum = 0;
  size_t done = 0;
  for (size_t row = 0; row < store.size(); ++row) {
    if (store.record(row).status != ImageStatus::kDone) continue;
    coverage_sum += store.record(row).coverage;
    ++done;
  }
  const nlohmann::json& all = json["all"];
  EXPECT_EQ(all["images"], 10);
  EXPECT_EQ(all["done"], 8);
  EXPECT_EQ(all["failed"], 2);
  EXPECT_NEAR(all["coverage"]["mean"].get<double>(), coverage_sum / done, 1e-9);
  EXPECT_EQ(json["blind_band_columns"], kBand);
  double share_sum = 0;
  for (const auto& setting : all["hints"]["settings"]) share_sum += setting["share"].get<double>();
  EXPECT_NEAR(share_sum, 1.0, 1e-9);

  // Per image: the band holes, on the right side for right images, where at least the last 32
  // columns (seen by no setting) are all holes.
  ASSERT_EQ(json["lowest_coverage"].size(), 8u);
  for (const auto& image : json["lowest_coverage"]) {
    const size_t row = image["row"];
    const double share = image["blind_band_hole_share"];
    EXPECT_NEAR(share, BandHoleShare(store, row), 1e-12) << image;
    EXPECT_GE(share, 32.0 / kBand) << image;
  }
  ASSERT_EQ(json["failed"].size(), 2u);
  EXPECT_EQ(json["failed"][0]["image"], std::string(kSequence) + " 2 l");
  EXPECT_NE(json["failed"][0]["error"].get<std::string>().find("0000000002.png"),
            std::string::npos);
}

TEST_F(InspectTest, TextAndCsvShowTheSameStore) {
  ASSERT_EQ(Inspect(""), 0) << output_;
  for (const char* expected :
       {"10 images (8 done, 2 failed, 0 pending) in 1 sequence, hints 256x80",
        "sweep of 3 settings: 1x32,3x32,3x48", "Images and coverage", "Holes and distributions",
        "Sweep settings", "Lowest coverage", "Most holes outside the blind band",
        "Failed images"}) {
    EXPECT_NE(output_.find(expected), std::string::npos) << expected << " in\n" << output_;
  }
  EXPECT_TRUE(std::regex_search(output_, std::regex(R"(\n +all +10 +8 +2 +0 +0\.\d{4})")))
      << output_;

  ASSERT_EQ(Inspect("--csv"), 0) << output_;
  std::istringstream csv(output_);
  std::vector<std::string> lines;
  for (std::string line; std::getline(csv, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u) << output_;
  EXPECT_EQ(lines[1].rfind("all,10,8,2,0,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind(std::string(kSequence) + ",10,8,2,0,", 0), 0u) << lines[2];

  EXPECT_NE(Inspect("--json --csv"), 0);
}

TEST_F(InspectTest, ChosenImagesAreScoredAndBadOnesNamed) {
  ASSERT_EQ(Inspect(std::string("--image '") + kSequence + " 3 r' '" + kSequence + " 2 r'"), 0)
      << output_;
  EXPECT_NE(output_.find("Chosen images"), std::string::npos) << output_;
  EXPECT_TRUE(std::regex_search(
      output_, std::regex(std::string(R"(\n +7 )") + kSequence + R"( 3 r +done +0\.\d{4})")))
      << output_;
  EXPECT_TRUE(
      std::regex_search(output_, std::regex(std::string(R"(\n +5 )") + kSequence + " 2 r +failed")))
      << output_;

  EXPECT_EQ(Inspect(std::string("--image '") + kSequence + " 42 l'"), 1) << output_;
  EXPECT_NE(output_.find("does not hold the image '" + std::string(kSequence) + " 42 l'"),
            std::string::npos)
      << output_;
  EXPECT_NE(Inspect("--image 'not an image line'"), 0) << output_;
  EXPECT_EQ(testing::RunDepthHints("inspect " + (*root_ / "absent.h5").string(), &output_), 1);
  EXPECT_NE(output_.find("absent.h5"), std::string::npos) << output_;
}

TEST_F(InspectTest, ThePicturePageRendersInHeadlessChromium) {
  ASSERT_TRUE(fs::exists(kChromium)) << kChromium << " is missing: ./setup.sh installs chromium";
  const fs::path dir = testing::MakeScratchDir("inspect_pictures");
  const fs::path pictures = dir / "report";
  ASSERT_EQ(Inspect("--worst 3 --pictures " + pictures.string()), 0) << output_;
  size_t pngs = 0;
  for (const auto& entry : fs::recursive_directory_iterator(pictures)) {
    pngs += entry.path().extension() == ".png";
  }
  // Three charts, and a sheet for each image in either list of the three worst.
  EXPECT_GE(pngs, 3u + 3u);
  EXPECT_LE(pngs, 3u + 6u);
  EXPECT_NE(output_.find(fmt::format("pictures: {} PNGs in {}", pngs, pictures.string())),
            std::string::npos)
      << output_;

  const std::string command =
      std::string(kChromium) +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync "
      "--user-data-dir=" +
      (dir / "profile").string() + " --dump-dom file://" + (pictures / "index.html").string();
  std::string dom;
  ASSERT_EQ(testing::RunShell(command, &dom), 0) << dom;
  // The page's own check ran after every picture loaded (or failed to).
  EXPECT_NE(dom.find(fmt::format("data-shown=\"{}\" data-total=\"{}\">{} of {} pictures shown",
                                 pngs, pngs, pngs, pngs)),
            std::string::npos)
      << dom;
  EXPECT_NE(dom.find("<td>2000_01_01_drive_0001_sync</td>"), std::string::npos) << dom;
  EXPECT_NE(dom.find("Most holes outside the blind band"), std::string::npos) << dom;
}

}  // namespace
}  // namespace depth_hints
