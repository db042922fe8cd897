// CSV stereo manifests: fields, paths, calibration, bad lines and ids that would leave the output.
#include "dataset/csv_manifest.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "dataset/stereo_manifest.h"
#include "manifest_test_support.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

TEST(CsvManifest, ReadsQuotedFieldsRelativePathsAndCalibration) {
  const fs::path dir = testing::MakeScratchDir("manifest_good");
  for (const char* image : {"a/left.png", "a/right.png", "b, c/im \"0\".png", "b, c/im1.png"}) {
    WriteFile(dir / "images" / image, "x");
  }
  const fs::path absolute_right = dir / "images" / "a" / "right.png";
  // BOM, CRLF, blank lines, blanks around fields, columns in another order, an absolute path.
  WriteFile(dir / "lists" / "pairs.csv",
            "\xEF\xBB\xBF"
            "left,id, right ,fx,baseline,doffs\r\n"
            "\r\n"
            "../images/a/left.png, first ," +
                absolute_right.string() +
                ",721.5,0.54,\r\n"
                "\"../images/b, c/im \"\"0\"\".png\",\"second, quoted\",\"../images/b, c/im1.png\","
                "999.421,0.193001,32.778\n"
                "  \n"
                "../images/a/right.png,third,../images/a/left.png,,,\n");
  const StereoManifest manifest = ReadStereoManifest((dir / "lists" / "pairs.csv").string());
  EXPECT_TRUE(Errors(manifest).empty()) << Errors(manifest)[0];
  ASSERT_EQ(manifest.lines.size(), 3u);
  EXPECT_EQ(manifest.sha256.size(), 64u);

  const ManifestLine& first = manifest.lines[0];
  EXPECT_EQ(first.line_number, 3);
  EXPECT_EQ(first.pair->sequence, "first");
  EXPECT_EQ(first.pair->frame, 0);
  EXPECT_FALSE(first.pair->only_side);
  EXPECT_EQ(first.pair->left_path, (dir / "images" / "a" / "left.png").string());
  EXPECT_EQ(first.pair->right_path, absolute_right.string());
  ASSERT_TRUE(first.pair->calibration);
  EXPECT_DOUBLE_EQ(first.pair->calibration->fx, 721.5);
  EXPECT_DOUBLE_EQ(first.pair->calibration->baseline, 0.54);
  EXPECT_DOUBLE_EQ(first.pair->calibration->doffs, 0.0);

  const ManifestPair& second = *manifest.lines[1].pair;
  EXPECT_EQ(second.sequence, "second, quoted");
  EXPECT_EQ(second.left_path, (dir / "images" / "b, c" / "im \"0\".png").string());
  EXPECT_DOUBLE_EQ(second.calibration->doffs, 32.778);

  EXPECT_EQ(manifest.lines[2].line_number, 6);
  EXPECT_FALSE(manifest.lines[2].pair->calibration);
}

TEST(CsvManifest, NamesEveryBadLineOnceAndKeepsTheGoodOnes) {
  const fs::path dir = testing::MakeScratchDir("manifest_bad");
  WriteFile(dir / "l.png", "x");
  WriteFile(dir / "r.png", "x");
  fs::create_directories(dir / "folder.png");
  const std::string path = (dir / "pairs.csv").string();
  const std::vector<std::pair<std::string, std::string>> bad_lines = {
      {"short,l.png", "missing column 'right'"},
      {"long,l.png,r.png,1,2,x", "6 fields, but the header has 5 columns"},
      {"missing,l.png,nope.png,,", "missing right image " + (dir / "nope.png").string()},
      {"folder,folder.png,r.png,,",
       "left image " + (dir / "folder.png").string() + " is not a file"},
      {"negative,l.png,r.png,-721,0.5", "fx '-721' is not a positive number"},
      {"zero,l.png,r.png,721,0", "baseline '0' is not a positive number"},
      {"text,l.png,r.png,721,half", "baseline 'half' is not a positive number"},
      {"lonely,l.png,r.png,721,", "fx is given without baseline"},
      {",l.png,r.png,,", "empty 'id'"},
      {"noleft,,r.png,,", "empty 'left'"},
      {"good,r.png,l.png,,", "id 'good' is already used on line 2"},
      {"same,l.png,l.png,,", "left and right are the same file"},
      {"\"open,l.png,r.png,,", "the quote opened at column 1 is not closed"},
      {"\"closed\"x,l.png,r.png,,", "text after the closing quote at column 9"},
  };
  std::string csv = "id,left,right,fx,baseline\ngood,l.png,r.png,721,0.54\n";
  for (const auto& [line, problem] : bad_lines) csv += line + "\n";
  csv += "also_good,l.png,r.png,,\n";
  WriteFile(path, csv);

  const StereoManifest manifest = ReadStereoManifest(path);
  EXPECT_EQ(PairNames(manifest), (std::vector<std::string>{"good", "also_good"}));
  const std::vector<std::string> errors = Errors(manifest);
  ASSERT_EQ(errors.size(), bad_lines.size());
  for (size_t i = 0; i < errors.size(); ++i) {
    const std::string where = path + ":" + std::to_string(i + 3) + ": ";
    EXPECT_EQ(errors[i].rfind(where, 0), 0u) << errors[i];
    EXPECT_NE(errors[i].find(bad_lines[i].second), std::string::npos)
        << "expected '" << bad_lines[i].second << "' in: " << errors[i];
  }
  // A bad line keeps its text, and the name of its pair once its id is known and new.
  const ManifestLine& negative = manifest.lines[5];
  EXPECT_EQ(negative.text, "negative,l.png,r.png,-721,0.5");
  ASSERT_TRUE(negative.pair);
  EXPECT_EQ(negative.pair->sequence, "negative");
  EXPECT_FALSE(manifest.lines[1].pair) << "a line without a right column names no pair";
  EXPECT_FALSE(manifest.lines[11].pair) << "a repeated id names no pair of its own";
}

TEST(CsvManifest, BadHeaderOrFileIsOneErrorNamingTheFile) {
  const fs::path dir = testing::MakeScratchDir("manifest_header");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"id,left\n", "the header has no 'right' column"},
      {"id,left,right,focal\n", "unknown column 'focal'"},
      {"id,left,right,left\n", "column 'left' appears twice"},
      {"\n\n", "no header row"},
  };
  for (const auto& [bytes, problem] : cases) {
    const std::string path = (dir / "manifest.csv").string();
    WriteFile(path, bytes);
    const std::string message = ThrownMessage([&] { ReadStereoManifest(path); });
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(problem), std::string::npos) << message;
  }
  const std::string missing = (dir / "absent.csv").string();
  EXPECT_NE(ThrownMessage([&] { ReadStereoManifest(missing); }).find(missing), std::string::npos);
}

// Ids name folders under export's output and rows of the store: one that would leave the
// folder, holds a NUL byte (a\0x and a\0y would both be stored as "a") or is not UTF-8 is a bad
// line, named with its line number; no two good lines share an id.
TEST(CsvManifest, RefusesIdsThatAreNotAFolderInsideTheOutput) {
  const fs::path dir = testing::MakeScratchDir("manifest_ids");
  for (const char* image : {"l.png", "r.png"}) WriteFile(dir / image, "x");
  const std::string nul_x("a\0x", 3), nul_y("a\0y", 3);
  WriteFile(dir / "pairs.csv",
            "id,left,right\n"
            "../../esc,l.png,r.png\n"
            "/abs,l.png,r.png\n" +
                nul_x + ",l.png,r.png\n" + nul_y +
                ",l.png,r.png\n"
                "\xfe\xff,l.png,r.png\n"
                "good/one,l.png,r.png\n"
                "good/one,l.png,r.png\n");
  const StereoManifest manifest = ReadStereoManifest((dir / "pairs.csv").string());
  EXPECT_EQ(PairNames(manifest), std::vector<std::string>{"good/one"});
  const std::vector<std::string> errors = Errors(manifest);
  ASSERT_EQ(errors.size(), 6u);
  const std::string csv = (dir / "pairs.csv").string();
  const std::string expected[] = {csv + ":2: id '../../esc' cannot be a folder name: it has a '..'",
                                  csv + ":3: id '/abs' cannot be a folder name: it is an absolute",
                                  csv + ":4: the line holds a NUL byte",
                                  csv + ":5: the line holds a NUL byte",
                                  csv +
                                      ":6: id '\\xfe\\xff' cannot be a folder name: it is not "
                                      "valid UTF-8",
                                  csv + ":8: id 'good/one' is already used on line 7"};
  for (size_t i = 0; i < errors.size(); ++i) {
    EXPECT_EQ(errors[i].rfind(expected[i], 0), 0u) << errors[i];
  }
  // Bad lines' text, which names their failed rows, is printable UTF-8.
  for (const ManifestLine& line : manifest.lines) {
    EXPECT_EQ(line.error.find('\0'), std::string::npos);
  }
}

// An image that is a symbolic link loop is named as such, not as missing.
TEST(CsvManifest, ASymlinkLoopIsNotCalledMissing) {
  const fs::path dir = testing::MakeScratchDir("manifest_loop");
  WriteFile(dir / "r.png", "x");
  fs::create_symlink(dir / "b.png", dir / "a.png");
  fs::create_symlink(dir / "a.png", dir / "b.png");
  WriteFile(dir / "pairs.csv", "id,left,right\nloop,a.png,r.png\n");
  const std::vector<std::string> errors = Errors(ReadStereoManifest((dir / "pairs.csv").string()));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("left image " + (dir / "a.png").string() +
                           " cannot be read: Too many levels of symbolic links"),
            std::string::npos)
      << errors[0];
}

}  // namespace
}  // namespace depth_hints
