// Training the depth network: one optimisation step (Trainer), checkpoints that resume exactly,
// and the whole loop over a split list with progress, per-epoch log lines and timings.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "train/depth_network.h"
#include "train/stereo_losses.h"
#include "train/training_data.h"

namespace depth_hints {

// Everything a checkpoint records besides the weights and the optimiser state.
struct TrainerConfig {
  cv::Size size{320, 96};  // training resolution, multiples of 32
  LossOptions loss;
  int batch_size = 4;
  double learning_rate = 1e-4;  // Adam; times lr_gamma every lr_step_epochs epochs
  int lr_step_epochs = 15;
  double lr_gamma = 0.1;
  uint64_t seed = 1;            // network initialisation, data order, augmentation, tie noise
  std::string encoder_weights;  // torchvision resnet18 state dict; empty: from scratch
};

struct StepResult {
  double total = 0, reprojection = 0, hint = 0, smoothness = 0;
  double hint_used_pixels = 0, hint_valid_pixels = 0;            // scale 0, summed over the batch
  double thin_hint_used_pixels = 0, thin_hint_valid_pixels = 0;  // of them on thin structures
  double seconds = 0;                                            // forward + backward + update
};

// The network, its Adam optimiser and the position in training. Every step is a function of
// the checkpointed state and the batch: the torch generator is reseeded from (seed, step).
class Trainer {
 public:
  // A fresh network (from scratch, seeded, or with the encoder weights) at epoch 0, step 0.
  explicit Trainer(const TrainerConfig& config);
  // Restores a checkpoint written by Save. Throws std::runtime_error naming the file.
  static std::unique_ptr<Trainer> FromCheckpoint(const std::string& path);

  StepResult Step(const TrainingBatch& batch);
  // Writes the weights, the optimiser state, the config and the position, durably (the output
  // rule, WriteOutputFile): serialised in memory, written beside `path`, synced, renamed into
  // place, the folder synced. Throws naming `path` on a full disk or another write error.
  void Save(const std::string& path) const;

  const TrainerConfig& config() const { return config_; }
  DepthNetwork& network() { return network_; }
  int64_t step() const { return step_; }
  int epoch() const { return epoch_; }                // the epoch being trained
  int64_t next_batch() const { return next_batch_; }  // its next batch
  void SetPosition(int epoch, int64_t next_batch);
  double LearningRate() const;  // of the current epoch

 private:
  TrainerConfig config_;
  DepthNetwork network_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  HintCamera camera_;
  int64_t step_ = 0;
  int epoch_ = 0;
  int64_t next_batch_ = 0;
};

// The network of a checkpoint in evaluation mode, and its training resolution.
DepthNetwork LoadCheckpointNetwork(const std::string& path, cv::Size* size);

struct EpochLog {
  int epoch = 0;  // 1-based
  int64_t steps = 0;
  double loss = 0, reprojection = 0, hint = 0, smoothness = 0;  // means over the epoch's steps
  double hint_used_share = 0;       // hint-used pixels / valid-hint pixels, scale 0
  double hint_coverage = 0;         // valid-hint pixels / pixels
  double thin_hint_used_share = 0;  // hint_used_share on thin structures (0 without thin masks)
  double learning_rate = 0;
  double seconds = 0, images_per_second = 0, data_wait_share = 0;
};

struct TrainOptions {
  TrainingDataOptions data;
  TrainerConfig trainer;  // resuming uses the checkpoint's (see given_options)
  int epochs = 20;        // total epochs; a resumed run trains up to this many
  // Stop when the run (counted from its first step, across --resume) has made so many steps,
  // saving last.pt; 0: no limit.
  int64_t max_steps = 0;
  std::string out_dir;    // epoch_<N>.pt every epoch, last.pt, train_log.jsonl, train_summary.json
  std::string resume;     // a checkpoint to continue from; empty: start afresh
  // Start afresh in an out_dir holding another run (its last.pt, train_log.jsonl or
  // train_summary.json), replacing it; without it (or `resume`) such a folder is refused.
  bool restart = false;
  // The options of `trainer` given explicitly, as named on the command line ("--size", "--batch",
  // "--loss", "--mask", "--lr", "--lr-step", "--lr-gamma", "--seed", "--smoothness",
  // "--no-automask"): resuming refuses one whose value differs from the checkpoint's.
  std::vector<std::string> given_options;
  int keep_checkpoints = 2;            // epoch_<N>.pt files kept, the newest; 0: all
  int threads = 0;                     // torch intra-op threads; 0: all cores
  int prefetch = 2;                    // batches loaded ahead, each on its own thread
  bool quiet = false;                  // no progress bar
  double log_interval_seconds = 30.0;  // progress lines when stderr is not a terminal
};

struct TrainSummary {
  TrainerConfig config;  // as trained (the checkpoint's when resuming)
  std::vector<EpochLog> epochs;
  int64_t steps = 0;
  double seconds = 0;
  double step_seconds = 0;       // mean forward + backward + update
  double images_per_second = 0;  // of the whole loop
  double data_wait_share = 0;    // share of the loop spent waiting for a batch
  double hint_used_share_start = 0, hint_used_share_end = 0;  // first / last 10 steps
  std::string last_checkpoint;
  int interrupted_by = 0;  // the stop signal that ended the run after a step; 0: it ran to the end
};

// Polled after every step: a signal number to stop (ScopedStopSignals::StopSignal), else 0.
using TrainStopCheck = std::function<int()>;

// Trains, printing a progress bar to stderr and one line per epoch to stdout, and writes the
// files listed at TrainOptions::out_dir. Throws std::runtime_error on bad data or options. When
// `stop` asks to, the step under way finishes, last.pt is written and the summary says
// interrupted_by; resuming from last.pt then trains exactly as an uninterrupted run would.
TrainSummary RunTraining(const TrainOptions& options, const TrainStopCheck& stop = {});

// Mean seconds of `steps` steps (after `warmup` more) on random batches of the config's batch
// size and resolution, with random hints, no data loading.
double BenchmarkStep(const TrainerConfig& config, int steps, int warmup);

// torch intra-op threads: `threads`, or all cores when 0 (LibTorch defaults to 1 here).
void SetTorchThreads(int threads);

}  // namespace depth_hints
