// The output rule under faults and in the places the table (output_rule_test.cc) does not reach:
// a full disk keeps the previous PNG and .npy files and fails a training checkpoint or summary
// cleanly, naming it; an input image is never picture's output; train keeps another run's
// folder; the speed cache of generate never falls back to /tmp, follows no planted link and
// names a malformed record.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "cli_support.h"
#include "small_disk.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

using testing::kSmallJob;
using testing::RunDepthHints;
using testing::SmallDisk;

std::string ReadText(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), {}};
}

// A sample tree of 2 frames and its store, in a fresh folder.
struct Made {
  fs::path dir, kitti, store;
};

Made MakeStore(const std::string& name) {
  Made made;
  made.dir = testing::MakeScratchDir(name);
  made.kitti = made.dir / "kitti";
  made.store = made.dir / "store.h5";
  EXPECT_TRUE(testing::MakeSampleStore(made.dir));
  return made;
}

// Fills the file system of `dir` to the last byte with one file.
void FillDisk(const fs::path& dir) {
  std::ofstream filler(dir / "filler", std::ios::binary);
  const std::string block(1 << 16, '\0');
  while (filler.write(block.data(), static_cast<std::streamsize>(block.size()))) {
  }
}

// The names in `dir` other than the filler, recursively, for "no temporary is left".
std::vector<std::string> Names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().filename() != "filler") {
      names.push_back(entry.path().lexically_relative(dir).string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

#define MOUNT_OR_SKIP(disk)                                          \
  if (!(disk).mounted()) {                                           \
    GTEST_SKIP() << "cannot mount a small tmpfs (" << (disk).error() \
                 << "): this test needs root or CAP_SYS_ADMIN";      \
  }

// The folder beside the store where a test mounts its small disk.
fs::path DiskFolder(const Made& made) {
  const fs::path dir = made.dir / "disk";
  fs::create_directories(dir);
  return dir;
}

// Runs `command`, which writes onto the small disk at `disk_dir`, calls `after_first`, fills the
// disk and runs it again: the second run must exit 1 saying that the disk is full and leave no
// temporary behind. Returns the second run's output.
std::string RunAgainOnAFullDisk(const std::string& command, const fs::path& disk_dir,
                                const std::function<void()>& after_first) {
  std::string output;
  EXPECT_EQ(RunDepthHints(command, &output), 0) << output;
  after_first();
  const std::vector<std::string> names = Names(disk_dir);
  FillDisk(disk_dir);
  EXPECT_EQ(RunDepthHints(command, &output), 1) << output;
  EXPECT_NE(output.find("No space left on device"), std::string::npos) << output;
  EXPECT_EQ(Names(disk_dir), names) << "a temporary was left";
  return output;
}

TEST(OutputFaults, PictureOnAFullDiskKeepsThePreviousPng) {
  const Made made = MakeStore("faults_picture_disk");
  const fs::path disk_dir = DiskFolder(made);
  SmallDisk disk(disk_dir, "1m");
  MOUNT_OR_SKIP(disk);
  const fs::path png = disk_dir / "hint.png";
  std::string before;
  const std::string output =
      RunAgainOnAFullDisk("picture " + made.store.string() + " --out " + png.string(), disk_dir,
                          [&] { before = ReadText(png); });
  EXPECT_NE(output.find(png.string()), std::string::npos) << output;
  EXPECT_TRUE(ReadText(png) == before) << "the previous picture was not kept whole";
}

TEST(OutputFaults, ExportOnAFullDiskKeepsEveryPreviousFile) {
  const Made made = MakeStore("faults_export_disk");
  const fs::path disk_dir = DiskFolder(made);
  SmallDisk disk(disk_dir, "2m");
  MOUNT_OR_SKIP(disk);
  const fs::path out = disk_dir / "npy";
  std::map<std::string, std::string> before;
  const std::string output =
      RunAgainOnAFullDisk("export " + made.store.string() + " " + out.string(), disk_dir, [&] {
        for (const auto& entry : fs::recursive_directory_iterator(out)) {
          if (entry.is_regular_file()) before[entry.path().string()] = ReadText(entry.path());
        }
      });
  EXPECT_NE(output.find(".npy"), std::string::npos) << output;
  EXPECT_EQ(before.size(), 5u) << "4 .npy files and the folder's marker";
  for (const auto& [path, bytes] : before) {
    EXPECT_TRUE(ReadText(path) == bytes) << path << " was not kept whole";
  }
}

TEST(OutputFaults, PictureNeverWritesOverItsInputImage) {
  const Made made = MakeStore("faults_picture_input");
  const fs::path image =
      made.kitti / "2000_01_01/2000_01_01_drive_0001_sync/image_02/data/0000000000.png";
  const std::string before = ReadText(image);
  ASSERT_FALSE(before.empty());
  std::string output;
  EXPECT_EQ(RunDepthHints("picture " + made.store.string() +
                              " --image '2000_01_01/2000_01_01_drive_0001_sync 0 l' --out " +
                              image.string() + " --overwrite",
                          &output),
            1)
      << output;
  EXPECT_NE(output.find(image.string() + " is the input image"), std::string::npos) << output;
  EXPECT_TRUE(ReadText(image) == before) << "the input image was written over";
}

// generate on the sample tree with `environment` ("env -u HOME ..." words) before the binary.
int GenerateWith(const std::string& environment, const Made& made, const std::string& out,
                 std::string* output, const std::string& extra = "") {
  return testing::RunShell(environment + " " + testing::DepthHintsBinary() + " generate" +
                               testing::SampleInputs(made.kitti) + kSmallJob + " --out " + out +
                               extra,
                           output);
}

TEST(OutputFaults, SpeedCacheHasNoSharedFallback) {
  const Made made = MakeStore("faults_speed_cache");
  const fs::path shared_record = "/tmp/.cache/depth-hints/generate_speed.json";
  struct stat before {};
  const bool existed = stat(shared_record.c_str(), &before) == 0;
  std::string output;
  ASSERT_EQ(GenerateWith("env -u HOME -u XDG_CACHE_HOME", made, (made.dir / "again.h5").string(),
                         &output),
            0)
      << output;
  struct stat after {};
  if (!existed) {
    EXPECT_FALSE(fs::exists(shared_record)) << "the speed was recorded in /tmp:\n" << output;
  } else {
    ASSERT_EQ(stat(shared_record.c_str(), &after), 0);
    EXPECT_EQ(after.st_mtim.tv_sec, before.st_mtim.tv_sec) << "written in /tmp:\n" << output;
    EXPECT_EQ(after.st_mtim.tv_nsec, before.st_mtim.tv_nsec) << "written in /tmp:\n" << output;
  }
  // --check says why there is no estimate.
  EXPECT_EQ(GenerateWith("env -u HOME -u XDG_CACHE_HOME", made, (made.dir / "c.h5").string(),
                         &output, " --check"),
            0)
      << output;
  EXPECT_NE(output.find("neither XDG_CACHE_HOME nor HOME"), std::string::npos) << output;
}

TEST(OutputFaults, SpeedCacheFollowsNoPlantedLink) {
  const Made made = MakeStore("faults_speed_link");
  const fs::path cache = made.dir / "cache";
  const fs::path record = cache / "depth-hints" / "generate_speed.json";
  fs::create_directories(record.parent_path());
  const fs::path victim = made.dir / "victim.txt";
  std::ofstream(victim) << "not the speed cache's\n";
  fs::create_symlink(victim, record);
  std::string output;
  ASSERT_EQ(GenerateWith("env XDG_CACHE_HOME=" + cache.string(), made,
                         (made.dir / "again.h5").string(), &output),
            0)
      << output;
  EXPECT_EQ(ReadText(victim), "not the speed cache's\n");
  EXPECT_TRUE(fs::is_symlink(record));
  EXPECT_NE(output.find(record.string() + " is a symbolic link"), std::string::npos) << output;
}

TEST(OutputFaults, MalformedSpeedRecordIsNamedAndKept) {
  const Made made = MakeStore("faults_speed_malformed");
  const fs::path cache = made.dir / "cache";
  const fs::path record = cache / "depth-hints" / "generate_speed.json";
  fs::create_directories(record.parent_path());
  std::ofstream(record) << R"({"seconds_per_image": "fast", "width": 320})";
  std::string output;
  const std::string environment = "env XDG_CACHE_HOME=" + cache.string();
  EXPECT_EQ(GenerateWith(environment, made, (made.dir / "c.h5").string(), &output, " --check"), 0)
      << output;
  EXPECT_NE(output.find("the speed record " + record.string() + " is not one"), std::string::npos)
      << output;
  // Not proven generate's, it is kept; generate says that it records no speed.
  ASSERT_EQ(GenerateWith(environment, made, (made.dir / "again.h5").string(), &output), 0)
      << output;
  EXPECT_EQ(ReadText(record), R"({"seconds_per_image": "fast", "width": 320})");
  EXPECT_NE(output.find("the speed is not recorded for --check: " + record.string()),
            std::string::npos)
      << output;
}

// One training step of the photometric loss at 64x64 into `out`.
std::string TrainLine(const Made& made, const fs::path& out) {
  return "train" + testing::SampleInputs(made.kitti) +
         " --loss photometric --size 64x64 --batch 1 --max-steps 1 --threads 2 --quiet --out " +
         out.string();
}

TEST(OutputFaults, TrainKeepsAFolderHoldingAnotherRun) {
  if (!testing::TrainerBuilt()) GTEST_SKIP() << "depth-hints-train is not built (no LibTorch)";
  const Made made = MakeStore("faults_train_other_run");
  const fs::path run = made.dir / "run";
  std::string output;
  ASSERT_EQ(RunDepthHints(TrainLine(made, run), &output), 0) << output;
  std::ofstream(run / "train_log.jsonl", std::ios::app) << "{\"an\": \"earlier line\"}\n";
  const std::string checkpoint = ReadText(run / "last.pt");
  const std::string log = ReadText(run / "train_log.jsonl");
  EXPECT_EQ(RunDepthHints(TrainLine(made, run) + " --seed 7", &output), 1) << output;
  EXPECT_NE(output.find(run.string() + " holds another training run"), std::string::npos) << output;
  EXPECT_TRUE(ReadText(run / "last.pt") == checkpoint) << "its last.pt was replaced";
  EXPECT_EQ(ReadText(run / "train_log.jsonl"), log);
  // --resume continues it, appending to its log.
  ASSERT_EQ(
      RunDepthHints(TrainLine(made, run) + " --resume " + (run / "last.pt").string(), &output), 0)
      << output;
  EXPECT_EQ(ReadText(run / "train_log.jsonl").rfind(log, 0), 0u) << "the log was truncated";
}

TEST(OutputFaults, TrainOnAFullDiskLeavesNoEmptySummary) {
  if (!testing::TrainerBuilt()) GTEST_SKIP() << "depth-hints-train is not built (no LibTorch)";
  const Made made = MakeStore("faults_train_disk");
  std::string output;
  ASSERT_EQ(RunDepthHints(TrainLine(made, made.dir / "measure"), &output), 0) << output;
  // Room for the checkpoint and the log (whole pages), none for the summary written after them.
  const auto pages = [](const fs::path& path) { return (fs::file_size(path) + 4095) / 4096; };
  const uintmax_t pages_needed =
      pages(made.dir / "measure" / "last.pt") + pages(made.dir / "measure" / "train_log.jsonl");
  const fs::path disk_dir = DiskFolder(made);
  SmallDisk disk(disk_dir, std::to_string(pages_needed * 4) + "k");
  MOUNT_OR_SKIP(disk);
  const fs::path run = disk_dir / "run";
  EXPECT_EQ(RunDepthHints(TrainLine(made, run), &output), 1) << output;
  EXPECT_NE(output.find((run / "train_summary.json").string()), std::string::npos) << output;
  EXPECT_NE(output.find("No space left on device"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(run / "train_summary.json")) << "an empty summary was left";
}

// LibTorch aborts when its own file write fails; the checkpoint goes through the output rule.
TEST(OutputFaults, TrainCheckpointOnAFullDiskExits1NamingIt) {
  if (!testing::TrainerBuilt()) GTEST_SKIP() << "depth-hints-train is not built (no LibTorch)";
  const Made made = MakeStore("faults_train_checkpoint_disk");
  const fs::path disk_dir = DiskFolder(made);
  SmallDisk disk(disk_dir, "4m");
  MOUNT_OR_SKIP(disk);
  const fs::path run = disk_dir / "run";
  std::string output;
  EXPECT_EQ(RunDepthHints(TrainLine(made, run), &output), 1) << output;
  EXPECT_NE(output.find((run / "last.pt").string() + ": cannot write: No space left on device"),
            std::string::npos)
      << output;
  EXPECT_EQ(Names(run), std::vector<std::string>{"train_log.jsonl"}) << "a temporary was left";
}

}  // namespace
}  // namespace depth_hints
