// The bench command end to end on a small synthetic tree: all three timings, their ratios as
// printed agree with the rates, (b)'s stage breakdown, and its store in --scratch.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "cli_support.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

// The number after `label` in `text` (the first match), or -1.
double NumberAfter(const std::string& text, const std::string& label) {
  std::smatch match;
  const std::regex pattern(label + R"(\s*([0-9]+(\.[0-9]+)?))");
  return std::regex_search(text, match, pattern) ? std::stod(match[1]) : -1.0;
}

TEST(Bench, TimesAllThreeRunsAndBreaksDownThePipeline) {
  const fs::path root = testing::MakeScratchDir("bench");
  ASSERT_TRUE(testing::MakeSampleTree(root / "kitti", 3));
  std::string output;
  const int status = testing::RunDepthHints("bench" + testing::SampleInputs(root / "kitti") +
                                                " --size 320x96 --max-images 2 --threads 2" +
                                                " --scratch " + (root / "scratch").string(),
                                            &output);
  ASSERT_EQ(status, 0) << output;
  EXPECT_NE(output.find("bench: 2 images at 320x96, 8 distinct SGBM runs each, 2 threads"),
            std::string::npos)
      << output;
  const double a = NumberAfter(output, R"(\(a\) bare OpenCV SGBM runs)");
  const double b = NumberAfter(output, R"(\(b\) whole pipeline, native matcher)");
  const double c = NumberAfter(output, R"(\(c\) bare native sweep, \w+ kernels)");
  ASSERT_GT(a, 0) << output;
  ASSERT_GT(b, 0) << output;
  ASSERT_GT(c, 0) << output;
  // The printed ratios are those of the printed rates (rounded to 3 and 2 decimals).
  EXPECT_NEAR(NumberAfter(output, R"(\(b\)/\(a\))"), b / a, 0.01 + 0.002 * b / a) << output;
  EXPECT_NEAR(NumberAfter(output, R"(\(c\)/\(a\))"), c / a, 0.01 + 0.002 * c / a) << output;
  EXPECT_NEAR(NumberAfter(output, R"(\(b\)/\(c\))"), b / c, 0.01 + 0.002 * b / c) << output;
  // Every stage of (b) took time, matching the most; none took longer than the run's wall time
  // on both threads (1 / b seconds per image, two threads).
  const double stages[] = {NumberAfter(output, "threads: read"), NumberAfter(output, "ms, match"),
                           NumberAfter(output, ", fuse"), NumberAfter(output, ", encode")};
  for (const double ms : stages) {
    EXPECT_GT(ms, 0) << output;
    EXPECT_LE(ms, 2 * 1e3 / b) << output;
  }
  EXPECT_GT(stages[1], stages[0]) << output;
  EXPECT_TRUE(fs::exists(root / "scratch/bench_store.h5")) << output;
}

}  // namespace
}  // namespace depth_hints
