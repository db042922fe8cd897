// Sharded runs: N shard stores made by `generate --shard K/N` merge into the store of a single
// run, image by image; merge refuses missing, incomplete and inconsistent shards, naming them.
#include <gtest/gtest.h>

#include <fstream>

#include "cli_support.h"
#include "store_equality.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

using testing::kSmallJob;

struct ShardedRun {
  fs::path dir;
  std::string inputs;
  fs::path reference;  // the single-process store
};

ShardedRun MakeRun(const std::string& name) {
  ShardedRun run;
  run.dir = testing::MakeScratchDir(name);
  EXPECT_TRUE(testing::MakeSampleTree(run.dir / "kitti", 7));
  // A bad line too, so that failures are merged as well.
  std::ofstream(run.dir / "kitti" / "split.txt", std::ios::app) << "not a split line\n";
  run.inputs = testing::SampleInputs(run.dir / "kitti") + kSmallJob;
  run.reference = run.dir / "single.h5";
  std::string output;
  EXPECT_EQ(
      testing::RunDepthHints("generate" + run.inputs + " --out " + run.reference.string(), &output),
      3)
      << output;
  return run;
}

std::string ShardArgs(const ShardedRun& run, int index, int count) {
  return "generate" + run.inputs + " --out " + (run.dir / "sharded.h5").string() + " --shard " +
         std::to_string(index) + "/" + std::to_string(count);
}

TEST(Merge, ShardsMergeIntoTheStoreOfOneRun) {
  const ShardedRun run = MakeRun("merge_equal");
  std::string output;
  for (int index = 0; index < 4; ++index) {
    const int status = testing::RunDepthHints(ShardArgs(run, index, 4), &output);
    EXPECT_TRUE(status == 0 || status == 3) << output;
    EXPECT_TRUE(fs::exists(run.dir / ("sharded.shard-" + std::to_string(index) + "-of-4.h5")));
  }
  const fs::path merged = run.dir / "sharded.h5";
  ASSERT_EQ(testing::RunDepthHints("merge --out " + merged.string(), &output), 3) << output;
  EXPECT_NE(output.find("4 shards, 15 images: 14 done, 1 failed"), std::string::npos) << output;
  testing::ExpectSameImages(run.reference.string(), merged.string());
  // Shards from the environment of a Slurm array with an offset give the same shard stores.
  const fs::path env_dir = run.dir / "from_env";
  fs::create_directories(env_dir);
  for (int id = 5; id < 8; ++id) {
    const std::string env = "SLURM_ARRAY_TASK_ID=" + std::to_string(id) +
                            " SLURM_ARRAY_TASK_MIN=5 SLURM_ARRAY_TASK_MAX=7 "
                            "SLURM_ARRAY_TASK_COUNT=3 ";
    testing::RunShell(env + testing::DepthHintsBinary() + " generate" + run.inputs + " --out " +
                          (env_dir / "h.h5").string(),
                      &output);
    EXPECT_NE(output.find("SLURM_ARRAY_TASK_ID=" + std::to_string(id)), std::string::npos)
        << output;
  }
  ASSERT_EQ(testing::RunDepthHints("merge --out " + (env_dir / "h.h5").string(), &output), 3)
      << output;
  testing::ExpectSameImages(run.reference.string(), (env_dir / "h.h5").string());
}

TEST(Merge, RefusesMissingIncompleteAndForeignShards) {
  const ShardedRun run = MakeRun("merge_refuse");
  std::string output;
  for (int index : {0, 2}) testing::RunDepthHints(ShardArgs(run, index, 3), &output);
  const fs::path merged = run.dir / "sharded.h5";
  const std::string shard1 = (run.dir / "sharded.shard-1-of-3.h5").string();

  // Missing: named by its path.
  EXPECT_EQ(testing::RunDepthHints("merge --out " + merged.string(), &output), 1);
  EXPECT_NE(output.find(shard1), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(merged));

  // Started but not finished: its journal is named and its progress given.
  testing::RunShell(testing::DepthHintsBinary() + " " + ShardArgs(run, 1, 3) +
                        " & pid=$!; for i in $(seq 200); do [ -e " + shard1 +
                        ".journal ] && break; sleep 0.02; done; kill -9 $pid",
                    &output);
  ASSERT_FALSE(fs::exists(shard1)) << "the shard finished before it was killed";
  EXPECT_EQ(testing::RunDepthHints("merge --out " + merged.string(), &output), 1);
  EXPECT_NE(output.find(shard1 + ".journal"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(merged));
  testing::RunDepthHints(ShardArgs(run, 1, 3), &output);
  ASSERT_TRUE(fs::exists(shard1)) << output;

  // A shard of another split list (other checksum) is refused, naming it and the attribute.
  std::ofstream(run.dir / "other_split.txt") << "2000_01_01/2000_01_01_drive_0001_sync 0 l\n";
  const fs::path foreign = run.dir / "foreign.h5";
  testing::RunDepthHints("generate --kitti-root " + (run.dir / "kitti").string() + " --split " +
                             (run.dir / "other_split.txt").string() + kSmallJob + " --out " +
                             foreign.string() + " --shard 0/1",
                         &output);
  const std::string foreign_shard = (run.dir / "foreign.shard-0-of-1.h5").string();
  ASSERT_TRUE(fs::exists(foreign_shard)) << output;
  EXPECT_EQ(
      testing::RunDepthHints("merge --out " + merged.string() + " " + foreign_shard + " " + shard1 +
                                 " " + (run.dir / "sharded.shard-2-of-3.h5").string(),
                             &output),
      1);
  EXPECT_NE(output.find(foreign_shard), std::string::npos) << output;
  EXPECT_NE(output.find("not of the same run"), std::string::npos) << output;

  // A store that is not a shard, and the same shard twice.
  EXPECT_EQ(testing::RunDepthHints("merge --out " + merged.string() + " " + run.reference.string(),
                                   &output),
            1);
  EXPECT_NE(output.find("not a shard store"), std::string::npos) << output;
  EXPECT_EQ(testing::RunDepthHints("merge --out " + merged.string() + " " + shard1 + " " + shard1,
                                   &output),
            1);
  EXPECT_NE(output.find("given twice"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(merged));

  // --out naming one of the shards it merges: refused, the shard kept byte for byte.
  const std::string shard2 = (run.dir / "sharded.shard-2-of-3.h5").string();
  const std::string shard2_bytes = [&] {
    std::ifstream file(shard2, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(file), {});
  }();
  EXPECT_EQ(testing::RunDepthHints("merge --out " + shard2 + " " +
                                       (run.dir / "sharded.shard-0-of-3.h5").string() + " " +
                                       shard1 + " " + shard2,
                                   &output),
            1);
  EXPECT_NE(output.find("is the shard store " + shard2 + " it merges"), std::string::npos)
      << output;
  {
    std::ifstream file(shard2, std::ios::binary);
    EXPECT_TRUE(std::string(std::istreambuf_iterator<char>(file), {}) == shard2_bytes);
  }

  ASSERT_EQ(testing::RunDepthHints("merge --out " + merged.string(), &output), 3) << output;
  testing::ExpectSameImages(run.reference.string(), merged.string());
}

// A file whose name holds a shard count no run makes is named, not a bare "stoi".
// A shard store whose placement attributes say a negative first row or split size (or an index
// outside its count) is refused, named with the numbers, and nothing is written.
TEST(Merge, NegativeShardRowRangesAreRefused) {
  const fs::path dir = testing::MakeScratchDir("merge_negative");
  ASSERT_TRUE(testing::MakeSampleTree(dir / "kitti", 2));
  const std::string inputs = testing::SampleInputs(dir / "kitti") + kSmallJob;
  std::string output;
  for (int index : {0, 1}) {
    ASSERT_EQ(testing::RunDepthHints("generate" + inputs + " --out " + (dir / "h.h5").string() +
                                         " --shard " + std::to_string(index) + "/2",
                                     &output),
              0)
        << output;
  }
  const fs::path shard0 = dir / "h.shard-0-of-2.h5", shard1 = dir / "h.shard-1-of-2.h5";
  for (const auto& [attribute, value] : std::vector<std::pair<std::string, int>>{
           {"shard_first_row", -1}, {"split_rows", -4}, {"shard_index", -1}, {"shard_count", -2}}) {
    const fs::path edited = dir / "edited" / "h.shard-1-of-2.h5";
    fs::create_directories(edited.parent_path());
    fs::copy_file(shard1, edited, fs::copy_options::overwrite_existing);
    const fs::path script = dir / "edit.py";
    std::ofstream(script) << "import h5py, numpy as np\nwith h5py.File('" << edited.string()
                          << "', 'r+') as f:\n    f.attrs['" << attribute << "'] = np.int32("
                          << value << ")\n";
    ASSERT_EQ(testing::RunShell(testing::SystemPython() + " " + script.string(), &output), 0)
        << output;
    const fs::path merged = dir / "merged.h5";
    EXPECT_EQ(testing::RunDepthHints(
                  "merge --out " + merged.string() + " " + shard0.string() + " " + edited.string(),
                  &output),
              1)
        << attribute;
    EXPECT_NE(output.find(edited.string() + ": bad shard store"), std::string::npos)
        << attribute << ": " << output;
    EXPECT_NE(output.find(std::to_string(value)), std::string::npos) << attribute << ": " << output;
    EXPECT_FALSE(fs::exists(merged)) << attribute;
  }
}

// Finding 14 of issue 25: a full disk during merge ended in a segfault (exit 139) after the
// error. Here the file size limit stands in for the disk (SIGXFSZ ignored: writes fail EFBIG).
TEST(Merge, AFullDiskExitsOneNamingTheFile) {
  const ShardedRun run = MakeRun("merge_full");
  std::string output;
  std::string shards;
  for (int index : {0, 1}) {
    const int status = testing::RunDepthHints(ShardArgs(run, index, 2), &output);
    ASSERT_TRUE(status == 0 || status == 3) << output;  // 3: the shard with the bad line
    shards += " " + (run.dir / ("sharded.shard-" + std::to_string(index) + "-of-2.h5")).string();
  }
  const fs::path merged = run.dir / "merged.h5";
  const uintmax_t store_kilobytes = fs::file_size(run.reference) / 1024;
  for (const uintmax_t limit : {store_kilobytes / 8, store_kilobytes / 2}) {
    EXPECT_EQ(testing::RunShell("trap '' XFSZ; ulimit -f " + std::to_string(limit) + "; " +
                                    testing::DepthHintsBinary() + " merge --out " +
                                    merged.string() + shards,
                                &output),
              1)
        << limit << " KB: " << output;
    EXPECT_NE(output.find(merged.string() + ".partial: "), std::string::npos) << output;
    EXPECT_FALSE(fs::exists(merged)) << limit;
    EXPECT_FALSE(fs::exists(merged.string() + ".partial")) << limit;
  }
}

TEST(Merge, AShardCountBeyondAnyRunIsNamed) {
  const fs::path dir = testing::MakeScratchDir("merge_count");
  const fs::path odd = dir / "x.shard-0-of-99999999999.h5";
  std::ofstream(odd) << "x";
  std::string output;
  EXPECT_EQ(testing::RunDepthHints("merge --out " + (dir / "x.h5").string(), &output), 1);
  EXPECT_NE(output.find(odd.string() + ": the shard count in its name is not a number of shards"),
            std::string::npos)
      << output;
}

}  // namespace
}  // namespace depth_hints
