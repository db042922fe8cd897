// Sharded runs: shard K of N makes rows [floor(K*M/N), floor((K+1)*M/N)) of a split list of M
// rows, so N shards cover every row exactly once, in split order, and each writes its own
// shard store "<out stem>.shard-K-of-N<ext>" (K zero-padded to the width of N).
// Plain values and pure functions: safe from any thread.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace depth_hints {

struct Shard {
  int index = 0;  // 0-based
  int count = 1;
};

// Parses "K/N" with 0 <= K < N; throws std::invalid_argument naming the text.
Shard ParseShard(const std::string& text);

// The first row and the end (one past the last) of `shard` in a split of `rows` rows.
std::pair<size_t, size_t> ShardRows(size_t rows, const Shard& shard);

// Where shard `shard` of a run writing `out_path` puts its store.
std::string ShardStorePath(const std::string& out_path, const Shard& shard);

// The shard stores of a run writing `out_path` that exist on disk, whatever their count.
std::vector<std::string> FindShardStores(const std::string& out_path);

// A shard and where it came from ("--shard", "SLURM_ARRAY_TASK_ID=9 of array 8-15", ...).
struct ShardChoice {
  Shard shard;
  std::string source;
};

using EnvironmentLookup = std::function<const char*(const char*)>;

// The shard of this process from its environment: a Slurm array task (its place in the array
// from SLURM_ARRAY_TASK_ID, _MIN, _MAX and _STEP, whatever the --array offset; the count from
// SLURM_ARRAY_TASK_COUNT), else a Kubernetes Indexed Job pod (JOB_COMPLETION_INDEX, with the
// count from `completions` or, when 0, DEPTH_HINTS_SHARD_COUNT). nullopt outside of both. Throws
// std::invalid_argument naming the variables for arrays that are not one evenly stepped range
// and for a completion index without a count.
std::optional<ShardChoice> ShardFromEnvironment(const EnvironmentLookup& lookup,
                                                int completions = 0);

}  // namespace depth_hints
