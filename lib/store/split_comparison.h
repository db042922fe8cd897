// How the rows of a store differ from the split list it must hold, line by line.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dataset/split_list.h"
#include "store/store_shard.h"

namespace depth_hints {

struct SplitDifference {
  std::string image;    // the split-line text of the line or row
  std::string message;  // one sentence naming the line or the row
};

// `row_names` are the store's rows as split lines (ToString of their ids; a malformed line's
// text). The store must hold the split's lines in order: all of them, or with `shard` the lines
// of its range. Lists each missing or misplaced line, then each row that is not a line.
std::vector<SplitDifference> SplitDifferences(const SplitList& split,
                                              const std::vector<std::string>& row_names,
                                              const std::optional<ShardPlacement>& shard);

}  // namespace depth_hints
