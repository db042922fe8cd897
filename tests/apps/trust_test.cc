// Nothing lost, nothing written outside, bounded memory on any input (issue 14): generate never
// replaces a file it did not make for this job (an input, a store of another job), one bad
// image never stops the others, and the summary and JSON outputs survive any bytes in a name.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

using testing::kSmallJob;

std::string ReadFile(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), {});
}

// A sample tree of `frames` frames under DIR/kitti, and a manifest DIR/pairs.csv of its pairs
// named pair/<n>, followed by `extra_lines`.
fs::path SampleManifest(const fs::path& dir, int frames, const std::string& extra_lines = "") {
  EXPECT_TRUE(testing::MakeSampleTree(dir / "kitti", frames));
  const fs::path images = dir / "kitti/2000_01_01/2000_01_01_drive_0001_sync";
  std::string csv = "id,left,right\n";
  for (int frame = 0; frame < frames; ++frame) {
    char stem[16];
    std::snprintf(stem, sizeof(stem), "%010d.png", frame);
    csv += "pair/" + std::to_string(frame) + "," + (images / "image_02/data" / stem).string() +
           "," + (images / "image_03/data" / stem).string() + "\n";
  }
  std::ofstream(dir / "pairs.csv", std::ios::binary) << csv << extra_lines;
  return dir / "pairs.csv";
}

// generate, a small job, from `manifest` to `store`; returns its exit status.
int GenerateFromManifest(const fs::path& manifest, const fs::path& store, std::string* output) {
  return testing::RunDepthHints(
      "generate --manifest " + manifest.string() + " --out " + store.string() + kSmallJob, output);
}

// Runs `depth-hints ARGS` with its standard output alone (the JSON of --json) written to `file`;
// returns its exit status.
int RunWithStdoutTo(const std::string& args, const fs::path& file, std::string* output) {
  return testing::RunShell(
      "(" + testing::DepthHintsBinary() + " " + args + " 2>/dev/null) > " + file.string(), output);
}

fs::path LeftImage(const fs::path& dir, int frame) {
  char stem[16];
  std::snprintf(stem, sizeof(stem), "%010d.png", frame);
  return dir / "kitti/2000_01_01/2000_01_01_drive_0001_sync/image_02/data" / stem;
}

// --out naming an input (the manifest, the split list, an image) is refused before anything is
// written or removed; the input keeps its bytes.
TEST(Trust, AnOutputThatIsAnInputIsRefusedBeforeAnythingIsTouched) {
  const fs::path dir = testing::MakeScratchDir("trust_out_input");
  const fs::path manifest = SampleManifest(dir, 2);
  const fs::path split = dir / "kitti" / "split.txt";
  const fs::path left = LeftImage(dir, 1);
  struct Case {
    std::string inputs;
    fs::path out;
    std::string what;
  };
  const Case cases[] = {
      {" --manifest " + manifest.string(), manifest, "is the manifest " + manifest.string()},
      {testing::SampleInputs(dir / "kitti"), split, "is the split list " + split.string()},
      {" --manifest " + manifest.string(), left, "is the left image " + left.string()},
      // Another spelling of the same file.
      {testing::SampleInputs(dir / "kitti"), dir / "kitti" / ".." / "kitti" / "split.txt",
       "is the split list"}};
  for (const Case& c : cases) {
    const std::string before = ReadFile(c.out);
    std::string output;
    EXPECT_EQ(testing::RunDepthHints("generate" + c.inputs + " --out " + c.out.string() + kSmallJob,
                                     &output),
              1)
        << output;
    EXPECT_NE(output.find(c.what), std::string::npos) << c.what << " in\n" << output;
    EXPECT_TRUE(ReadFile(c.out) == before) << c.out << " was changed";
    EXPECT_FALSE(fs::exists(c.out.string() + ".journal"));
  }
}

// A complete store of another job (other settings) is not replaced without --restart; a file
// that is not a store at all is not replaced even with it.
TEST(Trust, AStoreOfAnotherJobOrAFileThatIsNoStoreIsNotReplaced) {
  const fs::path dir = testing::MakeScratchDir("trust_foreign");
  const fs::path manifest = SampleManifest(dir, 2);
  const fs::path store = dir / "week.h5";
  const std::string job = "generate --manifest " + manifest.string() + " --out " + store.string();
  std::string output;
  ASSERT_EQ(testing::RunDepthHints(job + kSmallJob, &output), 0) << output;
  const std::string before = ReadFile(store);
  const std::string other_job = job + " --quiet --size 256x80 --sweep 1x32";
  EXPECT_EQ(testing::RunDepthHints(other_job, &output), 1) << output;
  EXPECT_NE(output.find(store.string() + " is a store of another job (sweep"), std::string::npos)
      << output;
  // Which value is whose: the store's first, this job's (--sweep 1x32) second.
  EXPECT_NE(output.find("' in the store but '1x32' in this job"), std::string::npos) << output;
  EXPECT_NE(output.find("--restart replaces it"), std::string::npos) << output;
  EXPECT_TRUE(ReadFile(store) == before) << "the store was changed";
  // The same job keeps it; --restart replaces it on purpose.
  EXPECT_EQ(testing::RunDepthHints(job + kSmallJob, &output), 0) << output;
  EXPECT_NE(output.find("was already complete"), std::string::npos) << output;
  EXPECT_EQ(testing::RunDepthHints(other_job + " --restart", &output), 0) << output;

  const fs::path notes = dir / "notes.h5";
  std::ofstream(notes) << "my notes\n";
  for (const char* restart : {"", " --restart"}) {
    EXPECT_EQ(testing::RunDepthHints("generate --manifest " + manifest.string() + " --out " +
                                         notes.string() + kSmallJob + restart,
                                     &output),
              1)
        << output;
    EXPECT_NE(output.find(notes.string() + " exists and is not a hint store"), std::string::npos)
        << output;
    EXPECT_EQ(ReadFile(notes), "my notes\n");
  }
}

// A failing manifest line whose text is not UTF-8: the run completes with status 3, the summary
// JSON is whole and parses, and so does inspect --json; the bytes are shown as \xNN.
TEST(Trust, ABadLineThatIsNotUtf8LeavesAWholeSummaryAndInspectJson) {
  const fs::path dir = testing::MakeScratchDir("trust_utf8");
  const fs::path manifest = SampleManifest(dir, 1, "bad\xff\xfe,missing.png\n");
  const fs::path store = dir / "hints.h5";
  std::string output;
  EXPECT_EQ(GenerateFromManifest(manifest, store, &output), 3) << output;
  const std::string summary_text = ReadFile(dir / "hints.summary.json");
  ASSERT_FALSE(summary_text.empty());
  const nlohmann::json summary = nlohmann::json::parse(summary_text);
  ASSERT_EQ(summary["failures"].size(), 1u);
  EXPECT_EQ(summary["failures"][0]["image"], "bad\\xff\\xfe,missing.png");
  EXPECT_EQ(RunWithStdoutTo("inspect --json " + store.string(), dir / "inspect.json", &output), 0)
      << output;
  EXPECT_NO_THROW(nlohmann::json::parse(ReadFile(dir / "inspect.json")))
      << ReadFile(dir / "inspect.json");
}

// A decompression bomb among good pairs fails alone, named, at once; the others are done.
TEST(Trust, ADecompressionBombFailsAloneAndTheOthersAreDone) {
  const fs::path dir = testing::MakeScratchDir("trust_bomb");
  std::ofstream(dir / "bomb.png", std::ios::binary) << testing::PngDeclaringSize(15000, 15000);
  const fs::path manifest = SampleManifest(
      dir, 2, "bomb," + (dir / "bomb.png").string() + "," + LeftImage(dir, 0).string() + "\n");
  std::string output;
  EXPECT_EQ(testing::RunDepthHints("generate --manifest " + manifest.string() + " --out " +
                                       (dir / "hints.h5").string() + kSmallJob,
                                   &output),
            3)
      << output;
  EXPECT_NE(output.find("4 of 6 images done, 2 failed"), std::string::npos) << output;
  EXPECT_NE(
      output.find((dir / "bomb.png").string() + ": the PNG header declares 15000x15000 pixels"),
      std::string::npos)
      << output;
}

// export of a store with failed images: the hints there are written, the images without one are
// counted and named (all of them in --json), and the status is 3.
TEST(Trust, ExportCountsAndNamesTheImagesWithoutAHint) {
  const fs::path dir = testing::MakeScratchDir("trust_export");
  const fs::path manifest =
      SampleManifest(dir, 1, "gone/1,nope_l.png,nope_r.png\ngone/2,nope_l.png,nope_r.png\n");
  const fs::path store = dir / "hints.h5";
  std::string output;
  ASSERT_EQ(GenerateFromManifest(manifest, store, &output), 3) << output;
  EXPECT_EQ(
      testing::RunDepthHints("export " + store.string() + " " + (dir / "ex").string(), &output), 3)
      << output;
  EXPECT_NE(output.find("export: 2 hints written under"), std::string::npos) << output;
  EXPECT_NE(output.find("export: 4 of 6 images have no hint, so no file (4 failed, 0 pending)"),
            std::string::npos)
      << output;
  EXPECT_NE(output.find("gone/1 0 l: failed: "), std::string::npos) << output;
  EXPECT_TRUE(fs::exists(dir / "ex/pair/0/image_02/0000000000.npy"));
  EXPECT_EQ(RunWithStdoutTo("export --json " + store.string() + " " + (dir / "ex2").string(),
                            dir / "export.json", &output),
            3)
      << output;
  const nlohmann::json json = nlohmann::json::parse(ReadFile(dir / "export.json"));
  EXPECT_EQ(json["written"], 2);
  EXPECT_EQ(json["images_without_hint"].size(), 4u);
}

// verify names at most 20 failed images and counts the rest; --json lists every one.
TEST(Trust, VerifyListsTwentyFailuresAndCountsTheRest) {
  const fs::path dir = testing::MakeScratchDir("trust_verify_list");
  std::string missing;
  for (int i = 0; i < 25; ++i) missing += "gone/" + std::to_string(i) + ",no_l.png,no_r.png\n";
  const fs::path manifest = SampleManifest(dir, 1, missing);
  const fs::path store = dir / "hints.h5";
  std::string output;
  ASSERT_EQ(GenerateFromManifest(manifest, store, &output), 3) << output;
  EXPECT_EQ(testing::RunDepthHints("verify --quiet " + store.string(), &output), 3) << output;
  size_t listed = 0;
  for (size_t at = output.find(": failed: "); at != std::string::npos;
       at = output.find(": failed: ", at + 1)) {
    ++listed;
  }
  EXPECT_EQ(listed, 20u) << output;
  EXPECT_NE(output.find("... and 30 more failed images (all listed by --json)"), std::string::npos)
      << output;
  EXPECT_NE(output.find("52 images (2 done, 50 failed, 0 pending)"), std::string::npos) << output;
  EXPECT_EQ(
      RunWithStdoutTo("verify --quiet --json " + store.string(), dir / "verify.json", &output), 3)
      << output;
  const nlohmann::json json = nlohmann::json::parse(ReadFile(dir / "verify.json"));
  EXPECT_EQ(json["failed"], 50);
  EXPECT_EQ(json["findings"].size(), 50u);
}

// evaluate with nothing to score (a manifest's images have no LiDAR ground truth) is an error, not
// a table of empty means with status 0.
TEST(Trust, EvaluateWithNothingScoredIsAnError) {
  const fs::path dir = testing::MakeScratchDir("trust_evaluate");
  const fs::path manifest = SampleManifest(dir, 1);
  const fs::path store = dir / "hints.h5";
  std::string output;
  ASSERT_EQ(GenerateFromManifest(manifest, store, &output), 0) << output;
  EXPECT_EQ(testing::RunDepthHints("evaluate --quiet " + store.string(), &output), 1) << output;
  EXPECT_NE(output.find("evaluate: no image was scored: of 2, "), std::string::npos) << output;
}

// A hint size no image may have is refused with the options, before a journal or store exists.
TEST(Trust, AHintSizeBeyondTheImageLimitsIsRefusedUpFront) {
  const fs::path dir = testing::MakeScratchDir("trust_size");
  const fs::path manifest = SampleManifest(dir, 1);
  std::string output;
  EXPECT_EQ(testing::RunDepthHints("generate --quiet --manifest " + manifest.string() + " --out " +
                                       (dir / "hints.h5").string() + " --size 100000x100000",
                                   &output),
            1)
      << output;
  EXPECT_NE(output.find("size '100000x100000' is beyond the largest image this tool makes"),
            std::string::npos)
      << output;
  EXPECT_FALSE(fs::exists(dir / "hints.h5.journal"));
  EXPECT_FALSE(fs::exists(dir / "hints.h5"));
}

// picture --out naming a folder says so, instead of OpenCV's "could not find a writer".
TEST(Trust, APictureWrittenToAFolderSaysItIsAFolder) {
  const fs::path dir = testing::MakeScratchDir("trust_picture");
  const fs::path manifest = SampleManifest(dir, 1);
  const fs::path store = dir / "hints.h5";
  std::string output;
  ASSERT_EQ(GenerateFromManifest(manifest, store, &output), 0) << output;
  fs::create_directories(dir / "pictures");
  EXPECT_EQ(testing::RunDepthHints(
                "picture " + store.string() + " --out " + (dir / "pictures").string(), &output),
            1)
      << output;
  EXPECT_NE(output.find((dir / "pictures").string() + " is a folder"), std::string::npos) << output;
}

// A calibration that float32 (the store's type) cannot hold fails its line, named, and the other
// lines are done: fx 1e308 would be stored as inf.
TEST(Trust, ACalibrationBeyondFloat32FailsItsLineOnly) {
  const fs::path dir = testing::MakeScratchDir("trust_calibration");
  SampleManifest(dir, 2);
  const std::string left0 = LeftImage(dir, 0).string(), left1 = LeftImage(dir, 1).string();
  std::string right0 = left0, right1 = left1;
  right0.replace(right0.find("image_02"), 8, "image_03");
  right1.replace(right1.find("image_02"), 8, "image_03");
  std::ofstream(dir / "calibrated.csv", std::ios::binary)
      << "id,left,right,fx,baseline\n"
      << "far/0," << left0 << "," << right0 << ",1e308,0.54\n"
      << "near/1," << left1 << "," << right1 << ",721.5,0.54\n";
  std::string output;
  EXPECT_EQ(testing::RunDepthHints("generate --manifest " + (dir / "calibrated.csv").string() +
                                       " --out " + (dir / "hints.h5").string() + kSmallJob,
                                   &output),
            3)
      << output;
  EXPECT_NE(output.find("is not a positive float32 number"), std::string::npos) << output;
  EXPECT_NE(output.find("2 of 4 images done, 2 failed"), std::string::npos) << output;
}

}  // namespace
}  // namespace depth_hints
