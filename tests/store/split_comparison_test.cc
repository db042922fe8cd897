#include "store/split_comparison.h"

#include <gtest/gtest.h>

namespace depth_hints {
namespace {

SplitList SplitOf(const std::vector<std::string>& texts) {
  SplitList split;
  split.path = "list.txt";
  for (size_t k = 0; k < texts.size(); ++k) {
    split.lines.push_back(ParseSplitLine(texts[k], static_cast<int>(k) + 1));
  }
  return split;
}

const std::vector<std::string> kLines = {"seq/a 0 l", "seq/a 0 r", "seq/a 1 l", "seq/a 1 r"};

TEST(SplitComparison, TheSameRowsInTheSameOrderDifferNowhere) {
  EXPECT_TRUE(SplitDifferences(SplitOf(kLines), kLines, std::nullopt).empty());
}

TEST(SplitComparison, NamesMisplacedMissingAndExtraRows) {
  const std::vector<std::string> rows = {"seq/a 0 r", "seq/a 0 l", "seq/a 1 l", "seq/b 7 l"};
  const std::vector<SplitDifference> differences =
      SplitDifferences(SplitOf(kLines), rows, std::nullopt);
  ASSERT_EQ(differences.size(), 4u);
  EXPECT_EQ(differences[0].image, "seq/a 0 l");
  EXPECT_EQ(differences[0].message,
            "line 1 of list.txt is row 1 of the store, not row 0: the order differs");
  EXPECT_EQ(differences[1].image, "seq/a 0 r");
  EXPECT_EQ(differences[2].image, "seq/a 1 r");
  EXPECT_EQ(differences[2].message, "line 4 of list.txt is not in the store");
  EXPECT_EQ(differences[3].image, "seq/b 7 l");
  EXPECT_EQ(differences[3].message, "row 3 is not a line of list.txt");
}

TEST(SplitComparison, AShardIsComparedWithItsRangeOfLines) {
  ShardPlacement shard;
  shard.index = 1;
  shard.count = 2;
  shard.first_row = 2;
  shard.split_rows = 4;
  EXPECT_TRUE(SplitDifferences(SplitOf(kLines), {"seq/a 1 l", "seq/a 1 r"}, shard).empty());
  const std::vector<SplitDifference> differences =
      SplitDifferences(SplitOf(kLines), {"seq/a 1 l", "seq/a 0 l"}, shard);
  ASSERT_EQ(differences.size(), 2u);
  EXPECT_EQ(differences[0].message, "line 4 of list.txt is not in the store");
  EXPECT_EQ(differences[1].message, "row 1 is not in lines 3..4 of list.txt");
}

}  // namespace
}  // namespace depth_hints
