// The output rule's module on its own: what it refuses, what it replaces, that a failed or
// abandoned write leaves the previous file and no temporary, and how a folder is claimed.
#include "util/output_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), {}};
}

size_t EntryCount(const fs::path& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), {}));
}

// The message of the OutputError `write` throws; fails the test when it throws none.
template <typename Write>
std::string ErrorOf(Write write) {
  try {
    write();
  } catch (const OutputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no OutputError";
  return {};
}

TEST(OutputFile, WritesANewFileAndRefusesAForeignOne) {
  const fs::path dir = testing::MakeScratchDir("output_file_new");
  const fs::path path = dir / "a.txt";
  OutputRule rule;
  rule.job = "test of a";
  WriteOutputFile(path.string(), "one\n", rule);
  EXPECT_EQ(ReadText(path), "one\n");
  const std::string message = ErrorOf([&] { WriteOutputFile(path.string(), "two\n", rule); });
  EXPECT_NE(message.find(path.string() + " exists and was not made by depth-hints for this job "
                                         "(test of a)"),
            std::string::npos)
      << message;
  EXPECT_EQ(ReadText(path), "one\n");
  rule.made_for_job = [](const std::string& existing) { return ReadText(existing) == "one\n"; };
  WriteOutputFile(path.string(), "two\n", rule);
  EXPECT_EQ(ReadText(path), "two\n");
  EXPECT_EQ(EntryCount(dir), 1u);
}

TEST(OutputFile, AnAbandonedWriteKeepsThePreviousFileAndNoTemporary) {
  const fs::path dir = testing::MakeScratchDir("output_file_abandoned");
  const fs::path path = dir / "a.txt";
  std::ofstream(path) << "previous\n";
  OutputRule rule;
  rule.overwrite = true;
  {
    OutputFile file(path.string(), rule);
    file.Write("half of the new");
    EXPECT_EQ(EntryCount(dir), 2u);  // the temporary beside it
  }                                  // destroyed without Commit: an error on the way
  EXPECT_EQ(ReadText(path), "previous\n");
  EXPECT_EQ(EntryCount(dir), 1u);
}

TEST(OutputFile, RefusesLinksFoldersAndInputs) {
  const fs::path dir = testing::MakeScratchDir("output_file_refusals");
  OutputRule rule;
  rule.overwrite = true;
  const fs::path victim = dir / "victim.txt";
  std::ofstream(victim) << "victim\n";
  fs::create_symlink(victim, dir / "link.txt");
  EXPECT_NE(ErrorOf([&] {
              WriteOutputFile((dir / "link.txt").string(), "x", rule);
            }).find("is a symbolic link"),
            std::string::npos);
  fs::create_directories(dir / "real");
  fs::create_directory_symlink(dir / "real", dir / "linked_folder");
  EXPECT_NE(ErrorOf([&] {
              WriteOutputFile((dir / "linked_folder" / "a").string(), "x", rule);
            }).find("its folder " + (dir / "linked_folder").string() + " is a symbolic link"),
            std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir / "real"));
  EXPECT_NE(
      ErrorOf([&] { WriteOutputFile((dir / "real").string(), "x", rule); }).find("is a folder"),
      std::string::npos);
  // An input, under another name (a hard link), even with overwrite.
  fs::create_hard_link(victim, dir / "hard.txt");
  FileSet inputs;
  inputs.Add(victim.string(), "the victim");
  rule.inputs = &inputs;
  EXPECT_NE(ErrorOf([&] {
              WriteOutputFile((dir / "hard.txt").string(), "x", rule);
            }).find("hard.txt is the victim: an input of this run is never written over"),
            std::string::npos);
  EXPECT_EQ(ReadText(victim), "victim\n");
}

TEST(OutputFile, PublishFileRenamesATemporaryInPlace) {
  const fs::path dir = testing::MakeScratchDir("output_file_publish");
  std::ofstream(dir / "a.partial") << "new\n";
  std::ofstream(dir / "a") << "old\n";
  PublishFile((dir / "a.partial").string(), (dir / "a").string());
  EXPECT_EQ(ReadText(dir / "a"), "new\n");
  EXPECT_FALSE(fs::exists(dir / "a.partial"));
}

TEST(ClaimOutputFolder, TakesNewEmptyOrOwnFoldersOnly) {
  const fs::path dir = testing::MakeScratchDir("output_folder_claim");
  ClaimOutputFolder((dir / "new").string(), "export of s.h5", false);
  EXPECT_EQ(ReadText(dir / "new" / kOutputMarkerName), "export of s.h5\n");
  std::ofstream(dir / "new" / "a.npy") << "ours";
  ClaimOutputFolder((dir / "new").string(), "export of s.h5", false);  // its own: taken again
  const std::string other =
      ErrorOf([&] { ClaimOutputFolder((dir / "new").string(), "export of t.h5", false); });
  EXPECT_NE(other.find("its .depth-hints-job says 'export of s.h5'"), std::string::npos) << other;
  fs::create_directories(dir / "foreign");
  std::ofstream(dir / "foreign" / "theirs.npy") << "theirs";
  const std::string foreign =
      ErrorOf([&] { ClaimOutputFolder((dir / "foreign").string(), "export of s.h5", false); });
  EXPECT_NE(foreign.find("e.g. theirs.npy"), std::string::npos) << foreign;
  EXPECT_FALSE(fs::exists(dir / "foreign" / kOutputMarkerName));
  fs::create_directory_symlink(dir / "new", dir / "link");
  for (const std::string& link : {(dir / "link").string(), (dir / "link").string() + "//"}) {
    EXPECT_NE(ErrorOf([&] {
                ClaimOutputFolder(link, "export of s.h5", true);
              }).find("is a symbolic link"),
              std::string::npos)
        << link;
  }
  ClaimOutputFolder((dir / "foreign").string(), "export of s.h5", true);
  EXPECT_EQ(ReadText(dir / "foreign" / kOutputMarkerName), "export of s.h5\n");
  EXPECT_EQ(ReadText(dir / "foreign" / "theirs.npy"), "theirs");
}

}  // namespace
}  // namespace depth_hints
