#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "pipeline/stop_signals.h"
#include "test_support.h"
#include "train/trainer.h"
#include "train_fixtures.h"

namespace depth_hints {
namespace {

using testing::SyntheticPairBatch;

double AbsRel(const torch::Tensor& predicted, const torch::Tensor& truth) {
  return ((predicted - truth).abs() / truth).mean().item<double>();
}

// Overfitting one pair with the Depth Hints loss. At the trainer's default learning rate (1e-4)
// the full-resolution output of this pair stays near its initial depth for ~450 steps (the
// coarser scales fit within 90) and then drops to the truth; at 1e-3 it gets there within ~100
// steps, so the test uses 1e-3 (measured over three pair/network seeds: abs rel 0.88 -> 0.10-0.32
// from step 90 on; the loss more than halves).
TEST(Training, StepsOnOneSyntheticPairDriveTheLossDownAndTheDepthTowardTheTruth) {
  SetTorchThreads(0);
  const int w = 128, h = 64;
  TrainingBatch batch = SyntheticPairBatch(w, h);
  const torch::Tensor truth = batch.stereo.hint.clone();
  // Hints: the true depth with holes in every fifth column, so the hint term has gaps.
  batch.stereo.hint.index_put_({"...", torch::indexing::Slice(0, torch::indexing::None, 5)}, 0.f);
  TrainerConfig config;
  config.size = cv::Size(w, h);
  config.batch_size = 2;
  config.learning_rate = 1e-3;
  config.loss.kind = LossKind::kDepthHints;
  Trainer trainer(config);
  // As `predict` sees the network: evaluation mode, the full-resolution output.
  auto depth_error = [&] {
    torch::NoGradGuard no_grad;
    trainer.network()->eval();
    return AbsRel(DepthFromSigmoid(trainer.network()->forward(batch.network_input)[0]), truth);
  };
  const double error_before = depth_error();
  double first_loss = 0, last_loss = 0;
  constexpr int kSteps = 200;
  for (int i = 0; i < kSteps; ++i) {
    const StepResult result = trainer.Step(batch);
    if (i < 5) first_loss += result.total / 5;
    if (i >= kSteps - 5) last_loss += result.total / 5;
  }
  const double error_after = depth_error();
  EXPECT_LT(last_loss, 0.5 * first_loss);
  EXPECT_GT(error_before, 0.5);  // the untrained network is far off
  EXPECT_LT(error_after, 0.5 * error_before);
  RecordProperty("abs_rel_before", std::to_string(error_before));
  RecordProperty("abs_rel_after", std::to_string(error_after));
}

TEST(Training, CheckpointResumeGivesTheSameNextStep) {
  SetTorchThreads(0);
  const int w = 128, h = 64;
  const TrainingBatch batch = SyntheticPairBatch(w, h);
  TrainerConfig config;
  config.size = cv::Size(w, h);
  config.batch_size = 2;
  config.loss.kind = LossKind::kDepthHints;
  config.loss.mask = HintMaskRule::kReference;
  config.seed = 5;
  Trainer trainer(config);
  for (int i = 0; i < 3; ++i) trainer.Step(batch);
  trainer.SetPosition(2, 1);
  const std::string path = (testing::MakeScratchDir("resume") / "checkpoint.pt").string();
  trainer.Save(path);
  const StepResult expected = trainer.Step(batch);

  std::unique_ptr<Trainer> resumed = Trainer::FromCheckpoint(path);
  EXPECT_EQ(resumed->step(), 3);
  EXPECT_EQ(resumed->epoch(), 2);
  EXPECT_EQ(resumed->next_batch(), 1);
  EXPECT_EQ(resumed->config().loss.kind, LossKind::kDepthHints);
  EXPECT_EQ(resumed->config().loss.mask, HintMaskRule::kReference);
  EXPECT_EQ(resumed->config().seed, 5u);
  const StepResult actual = resumed->Step(batch);
  EXPECT_DOUBLE_EQ(actual.total, expected.total);
  EXPECT_DOUBLE_EQ(actual.hint_used_pixels, expected.hint_used_pixels);
  const auto a = trainer.network()->named_parameters();
  const auto b = resumed->network()->named_parameters();
  ASSERT_EQ(a.size(), b.size());
  for (const auto& item : a) {
    ASSERT_TRUE(torch::equal(item.value(), b[item.key()])) << item.key();
  }
  // A fresh trainer with another seed takes a different step.
  config.seed = 6;
  Trainer other(config);
  EXPECT_NE(other.Step(batch).total, expected.total);
}

TEST(Training, ABrokenCheckpointIsNamed) {
  const std::filesystem::path dir = testing::MakeScratchDir("broken");
  const std::string path = (dir / "broken.pt").string();
  std::FILE* file = std::fopen(path.c_str(), "wb");
  std::fputs("not a checkpoint", file);
  std::fclose(file);
  try {
    Trainer::FromCheckpoint(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
  }
}

// A small trainer after one step, saved at `path`.
void SaveSmallCheckpoint(const std::string& path, float first_weight = 0.f) {
  const TrainingBatch batch = SyntheticPairBatch(64, 64);
  TrainerConfig config;
  config.size = cv::Size(64, 64);
  config.batch_size = 2;
  Trainer trainer(config);
  trainer.Step(batch);
  if (first_weight != 0.f) {
    torch::NoGradGuard no_grad;
    trainer.network()->parameters()[0].view(-1)[0] = first_weight;
  }
  trainer.Save(path);
}

std::string ResumeError(const std::string& path) {
  try {
    Trainer::FromCheckpoint(path);
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "(resumed)";
}

// LibTorch does not check the CRCs its archives record: one flipped bit resumed silently.
TEST(Training, ACheckpointWithAFlippedBitIsRefused) {
  const std::filesystem::path dir = testing::MakeScratchDir("checkpoint_flip");
  const std::string path = (dir / "last.pt").string();
  SaveSmallCheckpoint(path);
  ASSERT_EQ(ResumeError(path), "(resumed)");
  const auto size = std::filesystem::file_size(path);
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  file.seekg(static_cast<std::streamoff>(size / 2));
  const char byte = static_cast<char>(file.get() ^ 0x04);
  file.seekp(static_cast<std::streamoff>(size / 2));
  file.put(byte);
  file.close();
  const std::string error = ResumeError(path);
  EXPECT_EQ(error.find(path + ": damaged checkpoint (record "), 0u) << error;
  EXPECT_NE(error.find(" does not match its CRC-32); resume from another checkpoint"),
            std::string::npos)
      << error;
  EXPECT_THROW(LoadCheckpointNetwork(path, nullptr), std::runtime_error);
}

// NaN weights crashed LibTorch in the first step of the resumed run.
TEST(Training, ACheckpointWithNaNOrInfiniteWeightsIsRefused) {
  const std::filesystem::path dir = testing::MakeScratchDir("checkpoint_nan");
  for (const float weight : {std::nanf(""), INFINITY}) {
    const std::string path = (dir / "last.pt").string();
    SaveSmallCheckpoint(path, weight);
    const std::string error = ResumeError(path);
    EXPECT_EQ(error.find(path + ": its weight "), 0u) << error;
    EXPECT_NE(error.find(" holds NaN or infinite values; resume from another checkpoint"),
              std::string::npos)
        << error;
    EXPECT_THROW(LoadCheckpointNetwork(path, nullptr), std::runtime_error);
  }
}

// Options for a few fast steps on a 2-frame synthetic drive (4 images, batch 2: 2 steps per
// epoch), one torch thread so that runs are bit-for-bit repeatable.
TrainOptions SmallRun(const TrainingDataOptions& data, const std::filesystem::path& out) {
  TrainOptions options;
  options.data = data;
  options.trainer.size = data.size;
  options.trainer.batch_size = 2;
  options.trainer.loss.kind = LossKind::kDepthHints;
  options.trainer.seed = 7;
  options.epochs = 2;
  options.out_dir = out.string();
  options.threads = 1;
  options.prefetch = 1;
  options.quiet = true;
  return options;
}

void ExpectSameWeights(const std::string& a_path, const std::string& b_path) {
  DepthNetwork a = LoadCheckpointNetwork(a_path, nullptr);
  DepthNetwork b = LoadCheckpointNetwork(b_path, nullptr);
  const auto b_parameters = b->named_parameters();
  size_t compared = 0;
  for (const auto& item : a->named_parameters()) {
    ASSERT_TRUE(torch::equal(item.value(), b_parameters[item.key()])) << item.key();
    ++compared;
  }
  EXPECT_GT(compared, 0u);
}

// A stop signal (here SIGUSR1, as Slurm sends before a time limit, through the real handlers)
// ends training after the step under way with last.pt written; resuming from it gives exactly
// the weights of an uninterrupted run of the same steps. No .partial file is left behind.
TEST(Training, AStopSignalEndsAfterTheStepAndResumingContinuesExactly) {
  const std::filesystem::path root = testing::MakeScratchDir("train_stop");
  const TrainingDataOptions data = testing::WriteSyntheticDrive(root / "drive", 2, {192, 64});

  const TrainSummary whole = RunTraining(SmallRun(data, root / "whole"));
  ASSERT_EQ(whole.steps, 4);
  EXPECT_EQ(whole.interrupted_by, 0);

  TrainSummary stopped;
  {
    const ScopedStopSignals signals;
    int polls = 0;
    stopped = RunTraining(SmallRun(data, root / "stopped"), [&polls] {
      if (++polls == 3) std::raise(SIGUSR1);  // polled after each step: after step 3
      return ScopedStopSignals::StopSignal();
    });
  }
  EXPECT_EQ(stopped.interrupted_by, SIGUSR1);
  EXPECT_EQ(stopped.steps, 3);
  const std::string last = (root / "stopped" / "last.pt").string();
  ASSERT_TRUE(std::filesystem::exists(last));
  EXPECT_FALSE(std::filesystem::exists(last + ".partial"));
  std::unique_ptr<Trainer> checkpoint = Trainer::FromCheckpoint(last);
  EXPECT_EQ(checkpoint->step(), 3);
  EXPECT_EQ(checkpoint->epoch(), 1);
  EXPECT_EQ(checkpoint->next_batch(), 1);

  TrainOptions resume = SmallRun(data, root / "stopped");
  resume.resume = last;
  const TrainSummary rest = RunTraining(resume);
  EXPECT_EQ(rest.steps, 1);
  ExpectSameWeights((root / "whole" / "last.pt").string(), last);
  ExpectSameWeights((root / "whole" / "epoch_002.pt").string(),
                    (root / "stopped" / "epoch_002.pt").string());

  // The other stop signals (a terminal's Ctrl-C, a hang-up, a plain kill) do the same.
  for (const int signal_number : {SIGTERM, SIGINT, SIGHUP}) {
    const ScopedStopSignals signals;
    const std::filesystem::path out = root / ("signal_" + std::to_string(signal_number));
    const TrainSummary one = RunTraining(SmallRun(data, out), [signal_number] {
      std::raise(signal_number);
      return ScopedStopSignals::StopSignal();
    });
    EXPECT_EQ(one.interrupted_by, signal_number);
    EXPECT_EQ(one.steps, 1);
    EXPECT_TRUE(std::filesystem::exists(out / "last.pt"));
  }
}

// --max-steps is the run's length, not each invocation's: a resumed run stops at the same step.
TEST(Training, MaxStepsCountsTheWholeRunAcrossResumes) {
  const std::filesystem::path root = testing::MakeScratchDir("train_max_steps");
  const TrainingDataOptions data = testing::WriteSyntheticDrive(root / "drive", 2, {192, 64});
  TrainOptions first = SmallRun(data, root / "out");
  first.max_steps = 1;
  ASSERT_EQ(RunTraining(first).steps, 1);
  TrainOptions resume = first;
  resume.resume = (root / "out" / "last.pt").string();
  resume.max_steps = 2;
  EXPECT_EQ(RunTraining(resume).steps, 1) << "one more step makes two";
  EXPECT_EQ(RunTraining(resume).steps, 0) << "the run has made its two steps";
}

// --resume used to ignore a changed --lr (or --size, --batch, --loss, --seed) without a word.
TEST(Training, ResumingWithAChangedOptionIsRefusedNamingIt) {
  const std::filesystem::path root = testing::MakeScratchDir("train_resume_options");
  const TrainingDataOptions data = testing::WriteSyntheticDrive(root / "drive", 2, {192, 64});
  TrainOptions first = SmallRun(data, root / "out");
  first.max_steps = 1;
  ASSERT_EQ(RunTraining(first).steps, 1);
  const std::string last = (root / "out" / "last.pt").string();

  TrainOptions resume = SmallRun(data, root / "out");
  resume.resume = last;
  resume.trainer.learning_rate = 1e-3;
  resume.given_options = {"--seed", "--lr"};
  try {
    RunTraining(resume);
    FAIL() << "a changed --lr was resumed";
  } catch (const std::runtime_error& error) {
    EXPECT_EQ(std::string(error.what()),
              last +
                  ": --lr gives 0.001, but this checkpoint was trained with 0.0001: a resumed "
                  "run keeps the options it started with; drop --lr to resume, or train afresh "
                  "into another folder");
  }
  resume.trainer.learning_rate = first.trainer.learning_rate;
  resume.trainer.size = cv::Size(256, 64);
  resume.given_options = {"--size"};
  EXPECT_THROW(RunTraining(resume), std::runtime_error);
  // The same values given again resume.
  resume.trainer.size = first.trainer.size;
  resume.given_options = {"--size", "--batch", "--loss", "--lr", "--seed"};
  EXPECT_EQ(RunTraining(resume).steps, 3);
}

}  // namespace
}  // namespace depth_hints
