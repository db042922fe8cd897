#include "dataset/split_list.h"

#include <gtest/gtest.h>

#include <fstream>

#include "test_support.h"

namespace depth_hints {
namespace {

TEST(SplitList, ParsesPaddedAndUnpaddedFrames) {
  const SplitLine a = ParseSplitLine("2011_09_26/2011_09_26_drive_0022_sync 473 r", 1);
  ASSERT_TRUE(a.id);
  EXPECT_EQ(a.id->sequence, "2011_09_26/2011_09_26_drive_0022_sync");
  EXPECT_EQ(a.id->frame, 473);
  EXPECT_EQ(a.id->side, Side::kRight);
  const SplitLine b = ParseSplitLine("2011_09_26/2011_09_26_drive_0002_sync 0000000069 l", 2);
  ASSERT_TRUE(b.id);
  EXPECT_EQ(b.id->frame, 69);
  EXPECT_EQ(b.id->side, Side::kLeft);
}

TEST(SplitList, RejectsMalformedLinesWithTheReason) {
  for (const char* text : {"seq 12", "seq 12 l extra", "seq -3 l", "seq 1x l", "seq 12 x",
                           "seq 99999999999 l", "seq 12 left"}) {
    const SplitLine line = ParseSplitLine(text, 7);
    EXPECT_FALSE(line.id) << text;
    EXPECT_NE(line.error.find("line 7"), std::string::npos) << line.error;
    EXPECT_NE(line.error.find(text), std::string::npos) << line.error;
  }
}

TEST(SplitList, ReadsFileWithBlankLinesCrlfAndDuplicates) {
  const auto dir = testing::MakeScratchDir("split");
  const std::string path = (dir / "list.txt").string();
  std::ofstream(path, std::ios::binary) << "a/b 1 l\r\n\nbad line\na/b 1 r\na/b 0001 l\n";
  const SplitList list = ReadSplitList(path);
  ASSERT_EQ(list.lines.size(), 4u);
  EXPECT_TRUE(list.lines[0].id);
  EXPECT_EQ(list.lines[0].text, "a/b 1 l");
  EXPECT_FALSE(list.lines[1].id);
  EXPECT_EQ(list.lines[1].line_number, 3);
  EXPECT_TRUE(list.lines[2].id);
  EXPECT_FALSE(list.lines[3].id);
  EXPECT_NE(list.lines[3].error.find("same image as line 1"), std::string::npos);
  EXPECT_EQ(list.sha256.size(), 64u);
}

// A sequence is a folder under the KITTI root and under export's output: it must name exactly
// one folder inside them. NUL bytes and bytes that are not UTF-8 are refused too.
TEST(SplitList, RefusesSequencesThatAreNotAFolderInside) {
  const std::pair<std::string, std::string> cases[] = {{"../../esc 1 l", "'..' path part"},
                                                       {"/abs/x 1 l", "absolute path"},
                                                       {"a/./b 1 l", "'.' path part"},
                                                       {"a//b 1 l", "empty path part"},
                                                       {std::string("a\0x 1 l", 7), "NUL byte"},
                                                       {"a\xff 1 l", "not valid UTF-8"},
                                                       {"a\\b 1 l", "backslash"}};
  for (const auto& [text, reason] : cases) {
    const SplitLine line = ParseSplitLine(text, 4);
    EXPECT_FALSE(line.id) << text;
    EXPECT_NE(line.error.find("line 4"), std::string::npos) << line.error;
    EXPECT_NE(line.error.find(reason), std::string::npos) << line.error;
    // The message is printable UTF-8 whatever the line holds.
    EXPECT_EQ(line.error.find('\0'), std::string::npos) << line.error;
    EXPECT_EQ(line.error.find('\xff'), std::string::npos) << line.error;
  }
}

// A UTF-8 byte order mark (as Windows editors write) is not part of the first line.
TEST(SplitList, IgnoresAByteOrderMark) {
  const auto dir = testing::MakeScratchDir("split_bom");
  const std::string path = (dir / "list.txt").string();
  std::ofstream(path, std::ios::binary) << "\xEF\xBB\xBF"
                                           "a/b 1 l\na/b 2 r\n";
  const SplitList list = ReadSplitList(path);
  ASSERT_EQ(list.lines.size(), 2u);
  ASSERT_TRUE(list.lines[0].id) << list.lines[0].error;
  EXPECT_EQ(list.lines[0].id->sequence, "a/b");
  EXPECT_EQ(list.lines[0].text, "a/b 1 l");
}

// A 1 MB line is named by its start and its size, not echoed whole.
TEST(SplitList, ALongLineIsShortenedInItsMessage) {
  const std::string text = std::string(1 << 20, 'x') + " 1 l";
  const SplitLine line = ParseSplitLine(text, 2);
  EXPECT_FALSE(line.id);
  EXPECT_LT(line.error.size(), 1000u) << line.error.substr(0, 300);
  EXPECT_NE(line.error.find("(1048580 bytes)"), std::string::npos) << line.error.substr(0, 300);
}

TEST(SplitList, MissingFileNamesThePath) {
  try {
    ReadSplitList("/nonexistent/split.txt");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/split.txt"), std::string::npos);
  }
}

TEST(SplitList, Sha256MatchesKnownDigest) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(SplitList, ReadsTheReferenceEigenFullList) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const SplitList list =
      ReadSplitList((testing::SharedDir() / "splits/eigen_full/all_files.txt").string());
  ASSERT_EQ(list.lines.size(), 46976u);
  for (const SplitLine& line : list.lines) ASSERT_TRUE(line.id) << line.error;
}

TEST(SplitList, WritesWhatItReads) {
  const auto dir = testing::MakeScratchDir("split_write");
  const std::string path = (dir / "list.txt").string();
  const std::vector<ImageId> images = {{"d/s", 3, Side::kLeft}, {"d/s", 3, Side::kRight}};
  WriteSplitList(path, images);
  const SplitList list = ReadSplitList(path);
  ASSERT_EQ(list.lines.size(), 2u);
  EXPECT_EQ(*list.lines[1].id, images[1]);
}

}  // namespace
}  // namespace depth_hints
