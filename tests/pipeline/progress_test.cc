// The progress reporter's rate and ETA count only this run's items, and its last line can show
// the speed a summary measured.
#include "util/progress.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

namespace depth_hints {
namespace {

std::string Contents(std::FILE* file) {
  std::rewind(file);
  std::string text;
  char buffer[512];
  size_t read = 0;
  while ((read = std::fread(buffer, 1, sizeof(buffer), file)) > 0) text.append(buffer, read);
  return text;
}

TEST(ProgressReporter, RateAndEtaCountOnlyThisRunsItems) {
  std::FILE* log = std::tmpfile();
  ASSERT_NE(log, nullptr);
  ProgressReporter reporter("generate", 100, log, /*log_interval_seconds=*/0.0,
                            /*already_done=*/90);
  EXPECT_EQ(reporter.ItemsPerSecond(90), 0.0);
  reporter.Update(90, 0);  // nothing made by this run yet: no rate, no ETA
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  reporter.Update(92, 1);
  // 2 items of this run in >= 0.2 s: at most 10 per second (the 90 resumed would make ~460).
  const double rate = reporter.ItemsPerSecond(92);
  EXPECT_GT(rate, 0.0);
  EXPECT_LE(rate, 10.0);
  reporter.Finish(100, 1, 3.25);
  const std::string text = Contents(log);
  std::fclose(log);
  EXPECT_NE(text.find("generate: 90/100 images (90 from before), 0.00 images/s, ETA ?\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("generate: 92/100 images (90 from before), 1 failed,"), std::string::npos)
      << text;
  EXPECT_NE(text.find("generate: 100/100 images (90 from before), 1 failed, 3.25 images/s, took"),
            std::string::npos)
      << text;
}

TEST(ProgressReporter, NamesItsUnitAndEndsTheLineWithTheDetail) {
  std::FILE* log = std::tmpfile();
  ASSERT_NE(log, nullptr);
  ProgressReporter reporter("train", 40, log, /*log_interval_seconds=*/0.0, 0, "steps");
  reporter.Update(10, 0, "epoch 1/4, loss 0.2500");
  reporter.Finish(40, 0, 2.5, "epoch 4/4, loss 0.1250");
  const std::string text = Contents(log);
  std::fclose(log);
  EXPECT_NE(text.find("train: 10/40 steps, "), std::string::npos) << text;
  EXPECT_NE(text.find(" steps/s, ETA "), std::string::npos) << text;
  EXPECT_NE(text.find(", epoch 1/4, loss 0.2500\n"), std::string::npos) << text;
  EXPECT_NE(text.find("train: 40/40 steps, 2.50 steps/s, took 0s, epoch 4/4, loss 0.1250\n"),
            std::string::npos)
      << text;
}

TEST(ProgressReporter, FormatsDurations) {
  EXPECT_EQ(FormatDuration(42.4), "42s");
  EXPECT_EQ(FormatDuration(185), "3m05s");
  EXPECT_EQ(FormatDuration(3720), "1h02m");
  EXPECT_EQ(FormatDuration(-3), "0s");
}

}  // namespace
}  // namespace depth_hints
