#include <fmt/format.h>

#include <memory>

#include "commands.h"
#include "pipeline/stop_signals.h"
#include "train/depth_network.h"
#include "train/trainer.h"
#include "util/progress.h"

namespace depth_hints::cli {
namespace {

struct TrainArgs {
  TrainOptions options;
  std::string size = "320x96";
  std::string loss = "depth-hints";
  std::string mask = "ours";
  bool no_automask = false, no_flip = false, no_jitter = false;
  int bench_steps = 0;
};

void PrintSummary(const TrainSummary& s, const TrainerConfig& c) {
  fmt::print(
      "train: {} steps in {}: {:.3f} s per step (forward + backward + update, batch {}, "
      "{}x{}), {:.2f} images/s of the whole loop, {:.1f}% of it waiting for data\n",
      s.steps, FormatDuration(s.seconds), s.step_seconds, c.batch_size, c.size.width, c.size.height,
      s.images_per_second, 100 * s.data_wait_share);
  if (UsesHints(c.loss.kind)) {
    fmt::print(
        "train: hint used at {:.1f}% of hinted pixels over the first steps, {:.1f}% over "
        "the last\n",
        100 * s.hint_used_share_start, 100 * s.hint_used_share_end);
  }
  fmt::print("train: checkpoint {}\n", s.last_checkpoint);
}

int Run(TrainArgs& args) {
  TrainOptions& o = args.options;
  o.trainer.size = ParseSize(args.size);
  for (const int side : {o.trainer.size.width, o.trainer.size.height}) {
    if (side % kInputSideMultiple != 0 || side < kMinInputSide) {
      throw CLI::ValidationError(
          "--size", fmt::format("training size {}: width and height must be multiples of {} of "
                                "at least {} (the network halves the image 5 times and its "
                                "decoder needs 2 pixels at the smallest scale), e.g. 320x96",
                                args.size, kInputSideMultiple, kMinInputSide));
    }
  }
  o.trainer.loss.kind = ParseLossKind(args.loss);
  o.trainer.loss.mask = ParseHintMaskRule(args.mask);
  o.trainer.loss.automask = !args.no_automask;
  o.data.flip = !args.no_flip;
  o.data.colour_jitter = !args.no_jitter;
  if (args.bench_steps > 0) {
    SetTorchThreads(o.threads);
    const double seconds = BenchmarkStep(o.trainer, args.bench_steps, /*warmup=*/2);
    fmt::print(
        "train bench: {:.3f} s per step (forward + backward + Adam update), loss {}, batch "
        "{}, {}x{}, {} torch threads, {} steps after 2 warm-up\n",
        seconds, args.loss, o.trainer.batch_size, o.trainer.size.width, o.trainer.size.height,
        torch::get_num_threads(), args.bench_steps);
    return kExitOk;
  }
  if (o.data.kitti_root.empty() || o.data.split_path.empty() || o.out_dir.empty()) {
    throw CLI::ValidationError("train needs --kitti-root, --split and --out");
  }
  const ScopedStopSignals stop_signals;
  const TrainSummary summary = RunTraining(o, &ScopedStopSignals::StopSignal);
  PrintSummary(summary, summary.config);
  if (summary.interrupted_by) {
    fmt::print(
        "train: stopped by {} after step {}; {} holds it: run the same command with "
        "--resume {} to continue exactly\n",
        SignalName(summary.interrupted_by), summary.steps, summary.last_checkpoint,
        summary.last_checkpoint);
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

void AddTrainCommand(CLI::App& app, int* status) {
  auto args = std::make_shared<TrainArgs>();
  TrainOptions& o = args->options;
  TrainerConfig& c = o.trainer;
  CLI::App* command = app.add_subcommand(
      "train", "Train the monodepth2-style depth network from stereo pairs, with Depth Hints");
  command->add_option("--kitti-root", o.data.kitti_root, "KITTI raw root");
  command->add_option("--split", o.data.split_path,
                      "split list of base images ('<sequence> <frame> <l|r>')");
  command->add_option("--hints", o.data.hint_store, "hint store (.h5) covering the split");
  command->add_option("--out", o.out_dir, "folder for checkpoints and logs");
  command->add_option("--loss", args->loss, "photometric | depth-hints | l_ps | l_sum")
      ->capture_default_str();
  command
      ->add_option("--mask", args->mask,
                   "where the depth-hints loss uses the hint and the reprojection loss: ours (hint "
                   "where it reprojects better than the prediction) or reference (the reference "
                   "trainer's argmin over prediction, identity and hint)")
      ->check(CLI::IsMember({"ours", "reference"}))
      ->capture_default_str();
  command
      ->add_option("--min-hint-confidence", o.data.min_hint_confidence,
                   "treat hints whose stored confidence (1-255, generate --keep-confidence) is "
                   "below this as holes (0: use every hint)")
      ->check(CLI::Range(0, 255))
      ->capture_default_str();
  command->add_option("--size", args->size, "training resolution WIDTHxHEIGHT (multiples of 32)")
      ->capture_default_str();
  command->add_option("--batch", c.batch_size, "batch size")->capture_default_str();
  command->add_option("--epochs", o.epochs, "total epochs")->capture_default_str();
  command
      ->add_option(
          "--max-steps", o.max_steps,
          "stop once the run has made this many steps, counted from its start across --resume "
          "(0: no limit)")
      ->capture_default_str();
  command->add_option("--lr", c.learning_rate, "Adam learning rate")->capture_default_str();
  command->add_option("--lr-step", c.lr_step_epochs, "epochs between learning-rate drops")
      ->capture_default_str();
  command->add_option("--lr-gamma", c.lr_gamma, "learning-rate factor per drop")
      ->capture_default_str();
  command->add_option("--seed", c.seed, "seed of initialisation, order and augmentation")
      ->capture_default_str();
  command->add_option("--smoothness", c.loss.smoothness, "edge-aware smoothness weight")
      ->capture_default_str();
  command->add_flag("--no-automask", args->no_automask, "no identity automasking");
  command->add_flag("--no-flip", args->no_flip, "no random horizontal flips");
  command->add_flag("--no-jitter", args->no_jitter, "no colour jitter");
  command->add_option("--encoder-weights", c.encoder_weights,
                      "torchvision resnet18 state dict (torch.save) to start the encoder from");
  command->add_option("--resume", o.resume, "continue from this checkpoint");
  command->add_flag("--restart", o.restart,
                    "start afresh in an --out folder that holds another run, replacing its "
                    "checkpoints, log and summary (without it, or --resume, such a folder is "
                    "refused)");
  command
      ->add_option("--keep-checkpoints", o.keep_checkpoints,
                   "keep only the newest N epoch checkpoints (one is ~170 MB; 0: keep all; last.pt "
                   "is always kept)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_option("--threads", o.threads, "torch threads (0: all cores)")
      ->check(CountOrZero("all cores"))
      ->capture_default_str();
  command->add_option("--prefetch", o.prefetch, "batches loaded ahead, each on its own thread")
      ->capture_default_str();
  command
      ->add_option("--log-interval", o.log_interval_seconds,
                   "seconds between progress lines when stderr is not a terminal")
      ->capture_default_str();
  command->add_flag("--quiet", o.quiet, "no progress bar");
  command->add_option("--bench-steps", args->bench_steps,
                      "benchmark: time this many steps on random batches, then exit");
  command->callback([args, status, command] {
    for (const char* name : {"--size", "--batch", "--loss", "--mask", "--lr", "--lr-step",
                             "--lr-gamma", "--seed", "--smoothness", "--no-automask"}) {
      if (command->count(name) > 0) args->options.given_options.push_back(name);
    }
    *status = Run(*args);
  });
}

}  // namespace depth_hints::cli
