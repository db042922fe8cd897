#include "store/split_comparison.h"

#include <fmt/format.h>

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

#include "dataset/image_id.h"

namespace depth_hints {
namespace {

// A split line as generate names its row (see ImageRecord).
std::string SplitLineName(const SplitLine& line) {
  return line.id ? ToString(*line.id) : line.text;
}

}  // namespace

std::vector<SplitDifference> SplitDifferences(const SplitList& split,
                                              const std::vector<std::string>& row_names,
                                              const std::optional<ShardPlacement>& shard) {
  const size_t rows = row_names.size();
  size_t first_line = 0, line_count = split.lines.size();
  if (shard) {
    first_line = std::min(shard->first_row, split.lines.size());
    line_count = std::min(rows, split.lines.size() - first_line);
  }
  std::unordered_map<std::string, size_t> row_of_name;
  for (size_t row = 0; row < rows; ++row) row_of_name.emplace(row_names[row], row);
  std::unordered_set<std::string> line_names;
  std::vector<SplitDifference> differences;
  for (size_t row = 0; row < line_count; ++row) {
    const SplitLine& line = split.lines[first_line + row];
    const std::string name = SplitLineName(line);
    line_names.insert(name);
    if (row < rows && row_names[row] == name) continue;
    const auto found = row_of_name.find(name);
    differences.push_back(
        {name, found == row_of_name.end()
                   ? fmt::format("line {} of {} is not in the store", line.line_number, split.path)
                   : fmt::format("line {} of {} is row {} of the store, not row {}: the order "
                                 "differs",
                                 line.line_number, split.path, found->second, row)});
  }
  for (size_t row = 0; row < rows; ++row) {
    if (line_names.count(row_names[row]) > 0) continue;
    differences.push_back(
        {row_names[row],
         fmt::format("row {} is not {} of {}", row,
                     shard ? fmt::format("in lines {}..{}", first_line + 1, first_line + line_count)
                           : std::string("a line"),
                     split.path)});
  }
  return differences;
}

}  // namespace depth_hints
