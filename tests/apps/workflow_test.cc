// The user's day: --image-ext and the file each row read, pictures of every store layout with a
// title, coverage and colour bar, and the HTML report's contents list and equal-settings note.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli_support.h"
#include "store/hint_store_reader.h"
#include "store_equality.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

using testing::kSmallJob;

constexpr char kDrive[] = "2000_01_01/2000_01_01_drive_0001_sync";

fs::path Frame(const fs::path& root, int frame, const char* camera, const char* extension) {
  char stem[16];
  std::snprintf(stem, sizeof(stem), "%010d", frame);
  return root / kDrive / camera / "data" / (std::string(stem) + extension);
}

// Writes a JPEG copy beside the PNG of both cameras of `frame`.
void AddJpegCopies(const fs::path& root, int frame) {
  for (const char* camera : {"image_02", "image_03"}) {
    const cv::Mat image = cv::imread(Frame(root, frame, camera, ".png").string());
    ASSERT_TRUE(cv::imwrite(Frame(root, frame, camera, ".jpg").string(), image));
  }
}

std::string ReadText(const fs::path& path) {
  std::ifstream file(path);
  return std::string((std::istreambuf_iterator<char>(file)), {});
}

TEST(ImageExtension, AutoRefusesAFrameWithBothKindsAndTheChoiceIsRecorded) {
  const fs::path root = testing::MakeScratchDir("workflow_image_ext");
  ASSERT_TRUE(testing::MakeSampleTree(root / "kitti", 3));
  const fs::path kitti = root / "kitti";
  AddJpegCopies(kitti, 1);
  std::string output;
  const fs::path automatic = root / "auto.h5";
  EXPECT_EQ(testing::RunDepthHints("generate" + testing::SampleInputs(kitti) + kSmallJob +
                                       " --out " + automatic.string(),
                                   &output),
            3)
      << output;
  EXPECT_NE(output.find("both " + Frame(kitti, 1, "image_02", ".png").string() + " and " +
                        Frame(kitti, 1, "image_02", ".jpg").string() + " exist"),
            std::string::npos)
      << output;
  EXPECT_NE(output.find("--image-ext png or --image-ext jpg"), std::string::npos) << output;

  // Chosen: every row reads its kind, and the store says which file.
  for (const std::string kind : {"png", "jpg"}) {
    const fs::path store = root / (kind + ".h5");
    const int expected = kind == "png" ? 0 : 3;  // only frame 1 has JPEGs
    EXPECT_EQ(testing::RunDepthHints("generate" + testing::SampleInputs(kitti) + kSmallJob +
                                         " --image-ext " + kind + " --out " + store.string(),
                                     &output),
              expected)
        << output;
    const HintStoreReader reader(store.string());
    size_t done = 0;
    for (size_t row = 0; row < reader.size(); ++row) {
      const ImageRecord& record = reader.record(row);
      if (record.status != ImageStatus::kDone) continue;
      ++done;
      const std::string camera = record.id.side == Side::kLeft ? "image_02" : "image_03";
      EXPECT_EQ(
          record.image_path,
          fs::relative(Frame(kitti, record.id.frame, camera.c_str(), ("." + kind).c_str()), kitti)
              .generic_string());
    }
    EXPECT_EQ(done, kind == "png" ? 6u : 2u);
    if (kind == "jpg") {
      EXPECT_NE(
          output.find("missing image " + (kitti / kDrive / "image_02/data/0000000000").string() +
                      ".jpg (a .png exists: --image-ext png reads it)"),
          std::string::npos)
          << output;
    }
    ASSERT_EQ(testing::RunDepthHints("inspect --quiet --json " + store.string(), &output), 0)
        << output;
    const auto inspection = nlohmann::json::parse(output);
    EXPECT_EQ(inspection["image_extensions"]["." + kind], done) << output;
    ASSERT_EQ(testing::RunDepthHints("inspect --quiet " + store.string(), &output), 0);
    EXPECT_NE(output.find("image files read: " + std::to_string(done) + " ." + kind),
              std::string::npos)
        << output;
    EXPECT_NE(output.find("file read"), std::string::npos) << output;
  }
  // A manifest names its files itself.
  EXPECT_EQ(testing::RunDepthHints("generate --manifest m.csv --image-ext jpg --out x.h5", &output),
            1);
  EXPECT_NE(output.find("--image-ext: chooses among a KITTI raw tree's images"), std::string::npos)
      << output;
}

// A store made from a CSV manifest (whose ids are not KITTI frames).
fs::path ManifestStore(const fs::path& root, const std::string& sweep) {
  EXPECT_TRUE(testing::MakeSampleTree(root / "kitti", 2));
  const fs::path manifest = root / "pairs.csv";
  std::ofstream(manifest) << "id,left,right\n"
                          << "street/a,kitti/" << kDrive << "/image_02/data/0000000000.png,kitti/"
                          << kDrive << "/image_03/data/0000000000.png\n"
                          << "street/b,kitti/" << kDrive << "/image_02/data/0000000001.png,kitti/"
                          << kDrive << "/image_03/data/0000000001.png\n";
  const fs::path store = root / "manifest.h5";
  std::string output;
  EXPECT_EQ(
      testing::RunDepthHints("generate --quiet --size 256x80 --sweep " + sweep + " --manifest " +
                                 manifest.string() + " --out " + store.string(),
                             &output),
      0)
      << output;
  return store;
}

TEST(Pictures, PictureDrawsAManifestStoreWithTitleCoverageAndColourBar) {
  const fs::path root = testing::MakeScratchDir("workflow_picture");
  const fs::path store = ManifestStore(root, "1x32,3x32");
  const fs::path picture = root / "right.png";
  std::string output;
  ASSERT_EQ(testing::RunDepthHints(
                "picture " + store.string() + " --image 'street/b 0 r' --out " + picture.string(),
                &output),
            0)
      << output;
  EXPECT_NE(output.find("image_03/data/0000000001.png"), std::string::npos) << output;
  const cv::Mat image = cv::imread(picture.string());
  ASSERT_FALSE(image.empty());
  // At least 768 px wide (256 px hints enlarged 3x): title, coverage, input, hint, colour bar.
  EXPECT_EQ(image.cols, 768);
  EXPECT_GT(image.rows, 2 * 80 * 3 + 100);
  // A failed or unknown image is named, and nothing is written for it.
  EXPECT_EQ(testing::RunDepthHints("picture " + store.string() + " --image 'street/c 0 l' --out " +
                                       (root / "none.png").string(),
                                   &output),
            1);
  EXPECT_NE(output.find("does not list street/c 0 l"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(root / "none.png"));
}

TEST(Pictures, TheReportOfAManifestStoreHasItsInputsAContentsListAndTheEqualSettingsNote) {
  const fs::path root = testing::MakeScratchDir("workflow_report");
  const fs::path store = ManifestStore(root, "1x32,2x32,3x32");
  std::string output;
  ASSERT_EQ(testing::RunDepthHints(
                "inspect --quiet " + store.string() + " --pictures " + (root / "report").string(),
                &output),
            0)
      << output;
  EXPECT_EQ(output.find("warning"), std::string::npos) << output;  // every input image found
  EXPECT_NE(output.find("3x32 = 2x32 (OpenCV's SGBM uses only blockSize / 2"), std::string::npos)
      << output;
  const std::string html = ReadText(root / "report" / "index.html");
  EXPECT_NE(html.find("<h2 id=\"contents\">Contents</h2>"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"#charts\">Charts</a>"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"#lowest-coverage\">Lowest coverage</a>"), std::string::npos);
  EXPECT_NE(html.find("<h2 id=\"lowest-coverage\">"), std::string::npos);
  EXPECT_EQ(html.find("self-contained"), std::string::npos);
  EXPECT_NE(html.find("keep or share the folder as a whole"), std::string::npos);
}

TEST(RetryFailed, RedoesOnlyTheFailedRowsOfACompleteStore) {
  const fs::path root = testing::MakeScratchDir("workflow_retry");
  const fs::path kitti = root / "kitti";
  ASSERT_TRUE(testing::MakeSampleTree(kitti, 3));
  const std::string job = "generate" + testing::SampleInputs(kitti) + kSmallJob;
  std::string output;
  const fs::path reference = root / "reference.h5";
  ASSERT_EQ(testing::RunDepthHints(job + " --out " + reference.string(), &output), 0) << output;

  const fs::path missing = Frame(kitti, 2, "image_03", ".png");
  fs::rename(missing, root / "aside.png");
  const fs::path store = root / "hints.h5";
  ASSERT_EQ(testing::RunDepthHints(job + " --out " + store.string(), &output), 3) << output;
  EXPECT_NE(output.find("4 of 6 images done, 2 failed"), std::string::npos) << output;
  const auto modified = fs::last_write_time(store);
  // Without the image, a plain re-run keeps the complete store; --retry-failed tries again.
  ASSERT_EQ(testing::RunDepthHints(job + " --out " + store.string(), &output), 3) << output;
  EXPECT_NE(output.find("was already complete for this job"), std::string::npos) << output;
  EXPECT_EQ(fs::last_write_time(store), modified);

  fs::rename(root / "aside.png", missing);
  ASSERT_EQ(testing::RunDepthHints(job + " --retry-failed --out " + store.string(), &output), 0)
      << output;
  EXPECT_NE(output.find("6 of 6 images done, 0 failed (4 done by an earlier run)"),
            std::string::npos)
      << output;
  EXPECT_NE(output.find("the 2 images this run finished"), std::string::npos) << output;
  testing::ExpectSameImages(reference.string(), store.string());

  // Nothing to retry: no store of this job and no journal.
  EXPECT_EQ(
      testing::RunDepthHints(job + " --retry-failed --out " + (root / "new.h5").string(), &output),
      1);
  EXPECT_NE(output.find("--retry-failed: " + (root / "new.h5").string() +
                        " is not a complete store of this job"),
            std::string::npos)
      << output;
  EXPECT_EQ(testing::RunDepthHints(job + " --retry-failed --restart --out x.h5", &output), 1);
}

TEST(Check, CountsWhatIsThereEstimatesFromThisMachinesSpeedAndSuggestsTheRoot) {
  const fs::path root = testing::MakeScratchDir("workflow_check");
  const fs::path kitti = root / "kitti";
  ASSERT_TRUE(testing::MakeSampleTree(kitti, 3));
  fs::remove(Frame(kitti, 2, "image_02", ".png"));
  const std::string cache = " XDG_CACHE_HOME=" + (root / "cache").string() + " ";
  const auto generate = [&](const std::string& args, std::string* output) {
    return testing::RunShell(cache + testing::DepthHintsBinary() + " generate" + kSmallJob +
                                 " --split " + (kitti / "split.txt").string() + args,
                             output);
  };
  const std::string out = " --out " + (root / "hints.h5").string();
  std::string output;
  ASSERT_EQ(generate(" --check --kitti-root " + kitti.string() + out, &output), 0) << output;
  EXPECT_NE(output.find("generate --check: 4 of 6 images present, 2 missing or unreadable"),
            std::string::npos)
      << output;
  EXPECT_NE(output.find(kDrive), std::string::npos) << output;
  EXPECT_NE(output.find("missing image " + Frame(kitti, 2, "image_02", ".png").string()),
            std::string::npos)
      << output;
  EXPECT_NE(output.find("320x100 on disk"), std::string::npos) << output;
  EXPECT_NE(output.find("time         unknown: no generate has been timed on this machine"),
            std::string::npos)
      << output;
  EXPECT_FALSE(fs::exists(root / "hints.h5"));  // nothing written
  EXPECT_FALSE(fs::exists(root / "hints.h5.journal"));

  // A run records this machine's speed; the next check estimates from it.
  ASSERT_EQ(generate(" --kitti-root " + kitti.string() + out, &output), 3) << output;
  ASSERT_TRUE(fs::exists(root / "cache/depth-hints/generate_speed.json"));
  ASSERT_EQ(generate(" --check --kitti-root " + kitti.string() + out, &output), 0) << output;
  EXPECT_NE(output.find("on this machine: the last generate here made 4 images of 256x80"),
            std::string::npos)
      << output;
  EXPECT_NE(output.find("as the last store made here"), std::string::npos) << output;

  // A root one level too deep finds nothing and names the root that would have worked.
  ASSERT_EQ(generate(" --check --kitti-root " + (kitti / "2000_01_01").string() + out, &output), 1)
      << output;
  EXPECT_NE(output.find("0 of 6 images present"), std::string::npos) << output;
  EXPECT_NE(output.find("did you mean --kitti-root " + kitti.string() + "?"), std::string::npos)
      << output;
}

}  // namespace
}  // namespace depth_hints
