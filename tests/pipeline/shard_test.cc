// Shards cover a split list exactly once; the shard of an array task comes from its place in
// the array, whatever the --array offset or step.
#include "pipeline/shard.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <stdexcept>

#include "test_support.h"

namespace depth_hints {
namespace {

EnvironmentLookup Environment(std::map<std::string, std::string> variables) {
  return [variables = std::move(variables)](const char* name) -> const char* {
    const auto found = variables.find(name);
    return found == variables.end() ? nullptr : found->second.c_str();
  };
}

TEST(Shard, ParsesKOfN) {
  const Shard shard = ParseShard("3/8");
  EXPECT_EQ(shard.index, 3);
  EXPECT_EQ(shard.count, 8);
  for (const char* bad : {"8/8", "-1/4", "1/0", "1", "a/b", "1/4x", "", "/"}) {
    EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
  }
}

TEST(Shard, ShardsCoverEveryRowOnceInOrder) {
  for (size_t rows : {1u, 2u, 7u, 100u, 46976u}) {
    for (int count : {1, 2, 3, 7, 64, 100}) {
      size_t next = 0, smallest = rows, largest = 0;
      for (int index = 0; index < count; ++index) {
        const auto [first, end] = ShardRows(rows, {index, count});
        ASSERT_EQ(first, next) << rows << " rows, shard " << index << "/" << count;
        ASSERT_LE(first, end);
        smallest = std::min(smallest, end - first);
        largest = std::max(largest, end - first);
        next = end;
      }
      EXPECT_EQ(next, rows);
      EXPECT_LE(largest - smallest, 1u) << "shards are balanced";
    }
  }
}

TEST(Shard, NamesShardStoresBesideTheOutput) {
  EXPECT_EQ(ShardStorePath("/x/hints.h5", {3, 16}), "/x/hints.shard-03-of-16.h5");
  EXPECT_EQ(ShardStorePath("hints.h5", {0, 4}), "hints.shard-0-of-4.h5");
  const auto dir = testing::MakeScratchDir("shard_find");
  for (const char* name : {"h.shard-0-of-2.h5", "h.shard-1-of-2.h5", "h.shard-1-of-2.h5.journal",
                           "h.h5", "hx.shard-0-of-2.h5", "h.shard-0-of-2.summary.json"}) {
    std::ofstream(dir / name) << "x";
  }
  const std::vector<std::string> found = FindShardStores((dir / "h.h5").string());
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0], (dir / "h.shard-0-of-2.h5").string());
  EXPECT_EQ(found[1], (dir / "h.shard-1-of-2.h5").string());
}

TEST(Shard, FromASlurmArrayWithAnOffset) {
  const auto choice = ShardFromEnvironment(Environment({{"SLURM_ARRAY_TASK_ID", "12"},
                                                        {"SLURM_ARRAY_TASK_MIN", "10"},
                                                        {"SLURM_ARRAY_TASK_MAX", "17"},
                                                        {"SLURM_ARRAY_TASK_COUNT", "8"}}));
  ASSERT_TRUE(choice);
  EXPECT_EQ(choice->shard.index, 2);
  EXPECT_EQ(choice->shard.count, 8);
  EXPECT_NE(choice->source.find("SLURM_ARRAY_TASK_ID=12"), std::string::npos);
}

TEST(Shard, FromASteppedSlurmArray) {
  const auto choice = ShardFromEnvironment(Environment({{"SLURM_ARRAY_TASK_ID", "7"},
                                                        {"SLURM_ARRAY_TASK_MIN", "1"},
                                                        {"SLURM_ARRAY_TASK_MAX", "9"},
                                                        {"SLURM_ARRAY_TASK_STEP", "2"},
                                                        {"SLURM_ARRAY_TASK_COUNT", "5"}}));
  ASSERT_TRUE(choice);
  EXPECT_EQ(choice->shard.index, 3);
  EXPECT_EQ(choice->shard.count, 5);
}

TEST(Shard, RefusesSlurmArraysThatAreNotOneRange) {
  // --array=0,3,9: three tasks, but not an evenly stepped range.
  EXPECT_THROW(ShardFromEnvironment(Environment({{"SLURM_ARRAY_TASK_ID", "3"},
                                                 {"SLURM_ARRAY_TASK_MIN", "0"},
                                                 {"SLURM_ARRAY_TASK_MAX", "9"},
                                                 {"SLURM_ARRAY_TASK_COUNT", "3"}})),
               std::invalid_argument);
  EXPECT_THROW(ShardFromEnvironment(
                   Environment({{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "3"}})),
               std::invalid_argument);
}

TEST(Shard, FromAKubernetesCompletionIndex) {
  EXPECT_EQ(ShardFromEnvironment(Environment({{"JOB_COMPLETION_INDEX", "4"}}), 6)->shard.index, 4);
  const auto from_variable = ShardFromEnvironment(
      Environment({{"JOB_COMPLETION_INDEX", "1"}, {"DEPTH_HINTS_SHARD_COUNT", "3"}}));
  EXPECT_EQ(from_variable->shard.count, 3);
  try {
    ShardFromEnvironment(Environment({{"JOB_COMPLETION_INDEX", "1"}}));
    FAIL() << "a completion index without a count was taken";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("--shard-count"), std::string::npos);
  }
  EXPECT_THROW(ShardFromEnvironment(Environment({{"JOB_COMPLETION_INDEX", "3"}}), 3),
               std::invalid_argument);
}

TEST(Shard, NegativeIndicesCountsAndRangesAreRefused) {
  for (const char* bad : {"1/-4", "-1/-4", "0/-0", "0/-1", "-5/-4"}) {
    EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
  }
  using Variables = std::map<std::string, std::string>;
  for (const Variables& variables :
       {Variables{{"SLURM_ARRAY_TASK_ID", "-1"},
                  {"SLURM_ARRAY_TASK_MIN", "0"},
                  {"SLURM_ARRAY_TASK_MAX", "3"},
                  {"SLURM_ARRAY_TASK_COUNT", "4"}},
        Variables{{"SLURM_ARRAY_TASK_ID", "1"},
                  {"SLURM_ARRAY_TASK_MIN", "0"},
                  {"SLURM_ARRAY_TASK_MAX", "3"},
                  {"SLURM_ARRAY_TASK_COUNT", "-4"}},
        Variables{{"SLURM_ARRAY_TASK_ID", "-2"},
                  {"SLURM_ARRAY_TASK_MIN", "-3"},
                  {"SLURM_ARRAY_TASK_MAX", "0"},
                  {"SLURM_ARRAY_TASK_COUNT", "4"}},
        Variables{{"SLURM_ARRAY_TASK_ID", "2"},
                  {"SLURM_ARRAY_TASK_MIN", "0"},
                  {"SLURM_ARRAY_TASK_MAX", "6"},
                  {"SLURM_ARRAY_TASK_STEP", "-2"},
                  {"SLURM_ARRAY_TASK_COUNT", "4"}},
        Variables{{"JOB_COMPLETION_INDEX", "-1"}, {"DEPTH_HINTS_SHARD_COUNT", "3"}},
        Variables{{"JOB_COMPLETION_INDEX", "1"}, {"DEPTH_HINTS_SHARD_COUNT", "-3"}}}) {
    std::string text;
    for (const auto& [name, value] : variables) text += name + "=" + value + " ";
    EXPECT_THROW(ShardFromEnvironment(Environment(variables)), std::invalid_argument) << text;
  }
  EXPECT_THROW(ShardFromEnvironment(Environment({{"JOB_COMPLETION_INDEX", "1"}}), -3),
               std::invalid_argument);
}

TEST(Shard, NoneOutsideOfArrayJobs) {
  EXPECT_FALSE(ShardFromEnvironment(Environment({{"SLURM_JOB_ID", "5"}})));
}

}  // namespace
}  // namespace depth_hints
