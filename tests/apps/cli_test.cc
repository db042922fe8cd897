// The command line itself: misspelt commands and options get a suggestion, help is complete,
// bad options exit 1 with a message naming the real cause.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_support.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int status = -1;
  std::string output;
};

Outcome DepthHints(const std::string& args) {
  Outcome run;
  run.status = testing::RunDepthHints(args, &run.output);
  return run;
}

#define EXPECT_OUTPUT_HAS(run, text)                                                    \
  EXPECT_NE((run).output.find(text), std::string::npos) << "no '" << (text) << "' in\n" \
                                                        << (run).output

TEST(CommandLine, AMisspeltCommandGetsTheNearestOne) {
  const Outcome run = DepthHints("genrate --out x.h5");
  EXPECT_EQ(run.status, 1);
  EXPECT_OUTPUT_HAS(run, "unknown command 'genrate' (did you mean 'generate'?)");
  EXPECT_OUTPUT_HAS(run, "train");  // the list of commands names the trainer's too
  const Outcome far = DepthHints("frobnicate");
  EXPECT_EQ(far.status, 1);
  EXPECT_OUTPUT_HAS(far, "unknown command 'frobnicate'; the commands are: generate");
  EXPECT_EQ(far.output.find("did you mean"), std::string::npos) << far.output;
  // Asking for help does not hide the typo (CLI11 alone prints the top-level help, status 0).
  const Outcome help = DepthHints("genrate --help");
  EXPECT_EQ(help.status, 1);
  EXPECT_OUTPUT_HAS(help, "unknown command 'genrate' (did you mean 'generate'?)");
}

TEST(CommandLine, AMisspeltOptionGetsTheNearestOne) {
  const Outcome run = DepthHints("generate --kiti-root /tmp --split s.txt --out x.h5");
  EXPECT_EQ(run.status, 1);
  EXPECT_OUTPUT_HAS(run,
                    "generate does not take the option '--kiti-root' (did you mean "
                    "'--kitti-root'?)");
  EXPECT_OUTPUT_HAS(run, "run 'depth-hints generate --help' for the options");
  const Outcome inspect = DepthHints("inspect x.h5 --wrost 3");
  EXPECT_EQ(inspect.status, 1);
  EXPECT_OUTPUT_HAS(inspect, "'--wrost' (did you mean '--worst'?)");
}

TEST(CommandLine, NoSuggestionNamesAHiddenOldOptionName) {
  // bench still accepts --images (its name before 0.3), but a typo of it must not be pointed there.
  const Outcome run = DepthHints("bench --kitti-root /tmp --split s.txt --imagess 3");
  EXPECT_EQ(run.status, 1);
  EXPECT_OUTPUT_HAS(run, "bench does not take the option '--imagess'");
  EXPECT_EQ(run.output.find("did you mean '--images'"), std::string::npos) << run.output;
}

TEST(CommandLine, OptionErrorsExitOneWithARealMessage) {
  const Outcome missing = DepthHints("generate --kitti-root /tmp --split s.txt");
  EXPECT_EQ(missing.status, 1);
  EXPECT_OUTPUT_HAS(missing, "--out is required");
  const Outcome threads =
      DepthHints("generate --kitti-root /tmp --split s.txt --out x.h5 --threads -5");
  EXPECT_EQ(threads.status, 1);
  EXPECT_OUTPUT_HAS(threads, "--threads");
  EXPECT_OUTPUT_HAS(threads, "-5");
  EXPECT_EQ(threads.output.find("At Most"), std::string::npos) << threads.output;
  const Outcome size = DepthHints("generate --kitti-root /tmp --split s.txt --out x.h5 --size 12");
  EXPECT_EQ(size.status, 1);
  EXPECT_OUTPUT_HAS(size, "size '12' is not WIDTHxHEIGHT");
}

TEST(CommandLine, AnOutputInAMissingFolderIsNamedAsSuch) {
  const fs::path dir = testing::MakeScratchDir("cli_missing_folder");
  const fs::path out = dir / "no" / "such" / "a.h5";
  for (const std::string& command :
       {"generate --kitti-root " + dir.string() + " --split s.txt --out " + out.string(),
        "merge --out " + out.string(),
        "split --kitti-root " + dir.string() + " --out " + out.string()}) {
    const Outcome run = DepthHints(command);
    EXPECT_EQ(run.status, 1) << command;
    EXPECT_OUTPUT_HAS(run, "the folder " + (dir / "no" / "such").string() + " does not exist");
    EXPECT_EQ(run.output.find(".journal"), std::string::npos) << run.output;
  }
}

TEST(CommandLine, TopLevelHelpListsEveryCommandAndTheExitStatuses) {
  const Outcome run = DepthHints("--help");
  EXPECT_EQ(run.status, 0);
  for (const char* command : {"generate", "export", "picture", "inspect", "verify", "evaluate",
                              "merge", "bench", "sample", "split", "train", "predict"}) {
    EXPECT_OUTPUT_HAS(run, std::string("  ") + command);
  }
  EXPECT_OUTPUT_HAS(run, "Exit status: 0 all done; 1 ");
  EXPECT_OUTPUT_HAS(run, "75 stopped by a signal");
}

TEST(CommandLine, CommandHelpShowsRequiredOptionsAndAllOptions) {
  const Outcome generate = DepthHints("generate --help");
  EXPECT_EQ(generate.status, 0);
  EXPECT_OUTPUT_HAS(generate, "--out");
  EXPECT_OUTPUT_HAS(generate, "REQUIRED");
  const Outcome evaluate = DepthHints("evaluate --help");
  EXPECT_EQ(evaluate.status, 0);
  for (const char* option :
       {"--checkpoint", "--median-scaling", "--post-process", "--synthetic-truth"}) {
    EXPECT_OUTPUT_HAS(evaluate, option);
  }
}

TEST(CommandLine, OneOptionNameMeansOneThing) {
  // --images was a count in bench and a list in inspect: now --max-images and --image (the
  // name picture uses for one image of a store). The old names still work, unlisted.
  const Outcome bench = DepthHints("bench --help");
  EXPECT_OUTPUT_HAS(bench, "--max-images");
  EXPECT_EQ(bench.output.find("--images"), std::string::npos) << bench.output;
  const Outcome inspect = DepthHints("inspect --help");
  EXPECT_OUTPUT_HAS(inspect, "--image TEXT");
  EXPECT_EQ(inspect.output.find("--images"), std::string::npos) << inspect.output;
}

TEST(CommandLine, TrainRefusesASizeTheNetworkCannotTakeUpFront) {
  if (!testing::TrainerBuilt()) {
    GTEST_SKIP() << "depth-hints-train is not built (no LibTorch)";
  }
  for (const char* size : {"32x32", "320x48", "100x96"}) {
    const Outcome run = DepthHints(std::string("train --kitti-root /nowhere --split s.txt --out o "
                                               "--size ") +
                                   size);
    EXPECT_EQ(run.status, 1) << size;
    EXPECT_OUTPUT_HAS(run, std::string("training size ") + size +
                               ": width and height must be multiples of 32 of at least 64");
    EXPECT_EQ(run.output.find("libtorch"), std::string::npos) << run.output;
  }
}

}  // namespace
}  // namespace depth_hints
