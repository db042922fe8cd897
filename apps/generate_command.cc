#include <fmt/format.h>

#include <cstdlib>
#include <memory>

#include "commands.h"
#include "dataset/stereo_manifest.h"
#include "pipeline/generate_pipeline.h"
#include "util/progress.h"
#include "pipeline/stop_signals.h"

namespace depth_hints::cli {
namespace {

struct GenerateArgs {
  GenerateOptions options;
  std::string size = "1024x320";
  std::string layout;
  std::string root;
  std::string sides = "both";
  std::string sweep;
  std::string holes = "reference";
  std::string matcher = MatcherName(kDefaultMatcher);
  std::string shard;      // "K/N", "off", or empty: from the environment
  int shard_count = 0;    // for JOB_COMPLETION_INDEX
  double log_interval = 30.0;
  bool quiet = false;
};

// The shard asked for by --shard, else by the environment (Slurm array, Kubernetes Indexed
// Job); prints where it came from.
std::optional<Shard> ChooseShard(const GenerateArgs& args) {
  if (args.shard == "off") return std::nullopt;
  std::optional<ShardChoice> choice;
  try {
    if (!args.shard.empty()) {
      choice = ShardChoice{ParseShard(args.shard), "--shard"};
    } else {
      choice = ShardFromEnvironment([](const char* name) { return std::getenv(name); },
                                    args.shard_count);
    }
  } catch (const std::invalid_argument& error) {
    throw CLI::ValidationError("--shard", error.what());
  }
  if (!choice) return std::nullopt;
  fmt::print("generate: shard {}/{} (from {}), store {}\n", choice->shard.index,
             choice->shard.count, choice->source,
             ShardStorePath(args.options.out_path, choice->shard));
  std::fflush(stdout);
  return choice->shard;
}

void PrintSummary(const GenerateSummary& s) {
  const StageSeconds& t = s.stage_seconds;
  fmt::print("generate: {} of {} images done, {} failed{}\n", s.images_done, s.images_total,
             s.images_failed,
             s.images_resumed ? fmt::format(" ({} done by an earlier run)", s.images_resumed) : "");
  if (s.was_complete) {
    fmt::print(
        "generate: {} was already complete for this job and is kept as it is (--restart "
        "makes it again)\n",
        s.store_path);
  }
  if (s.interrupted_by) {
    fmt::print(
        "generate: stopped by {} with {} images to go; they are kept in {}: re-run the "
        "same command to resume\n",
        SignalName(s.interrupted_by), s.images_total - s.images_done - s.images_failed,
        s.journal_path);
  }
  fmt::print("  store        {} ({:.1f} MB, {:.0f} KB per image)\n", s.store_path,
             s.store_bytes / 1e6, s.images_done ? s.store_bytes / 1e3 / s.images_done : 0.0);
  fmt::print("  coverage     {:.4f} mean share of pixels with a hint\n", s.mean_coverage);
  fmt::print("  speed        {:.2f} images/s, {} wall\n", s.images_per_second,
             FormatDuration(s.wall_seconds));
  fmt::print(
      "  stage time   read {:.1f}s  match {:.1f}s  fuse {:.1f}s  encode {:.1f}s  "
      "write {:.1f}s (summed over threads)\n",
      t.read, t.match, t.fuse, t.encode, t.write);
  fmt::print("  peak memory  {:.0f} MiB\n", s.peak_memory_mib);
  constexpr size_t kListed = 20;
  for (size_t i = 0; i < std::min(kListed, s.failures.size()); ++i) {
    fmt::print("  failed: {}: {}\n", s.failures[i].image, s.failures[i].reason);
  }
  if (s.failures.size() > kListed) {
    fmt::print("  ... and {} more failures, all listed in the summary JSON\n",
               s.failures.size() - kListed);
  }
}

// The layouts, one per line, for --help.
std::string LayoutListing() {
  std::string listing = "Layouts (--layout NAME --root DIR):\n";
  for (const StereoLayoutInfo& info : StereoLayouts()) {
    listing += fmt::format("  {:<16} {}\n", info.name, info.description);
  }
  return listing +
         "A manifest (--manifest FILE) is a CSV with a header row: id,left,right and optionally "
         "fx,baseline,doffs (pixels at the source size, metres, pixels); paths relative to the "
         "manifest.";
}

// Turns --layout/--root (and --kitti-root) into the pipeline's choice of images.
void ChooseInputs(GenerateArgs& args) {
  GenerateOptions& options = args.options;
  if (args.layout.empty() != args.root.empty()) {
    throw CLI::ValidationError("--layout", "--layout and --root go together");
  }
  if (!args.layout.empty()) {
    const std::optional<StereoLayout> layout = FindStereoLayout(args.layout);
    if (layout == StereoLayout::kKittiRaw) {
      if (!options.kitti_root.empty()) {
        throw CLI::ValidationError("--layout", "give --layout kitti-raw --root or --kitti-root");
      }
      options.kitti_root = args.root;
    } else {
      options.layout = layout;
      options.layout_root = args.root;
    }
  }
  const bool split_listed = !options.kitti_root.empty();
  if (split_listed != !options.split_path.empty()) {
    throw CLI::ValidationError("--split", split_listed
                                              ? "a KITTI raw root needs --split"
                                              : "--split goes with --kitti-root (or --layout "
                                                "kitti-raw)");
  }
  if (split_listed && args.sides != "both") {
    throw CLI::ValidationError("--sides", "a split list names the side of every image itself");
  }
  options.sides = args.sides == "left"    ? SideChoice::kLeft
                  : args.sides == "right" ? SideChoice::kRight
                                          : SideChoice::kBoth;
}

int Run(GenerateArgs& args) {
  GenerateOptions& options = args.options;
  ChooseInputs(args);
  options.hint_size = ParseSize(args.size);
  if (args.sweep.empty()) {
    options.scale_sweep = true;
  } else {
    options.sweep.settings = ParseSweepSettings(args.sweep);
  }
  options.fusion.hole_rule = *ParseHoleRule(args.holes);  // checked by CLI11
  options.matcher = ParseMatcherKind(args.matcher);
  options.tool_version = DEPTH_HINTS_VERSION;
  options.shard = ChooseShard(args);

  std::unique_ptr<ProgressReporter> reporter;
  const ScopedStopSignals stop_signals;
  const GenerateSummary summary = RunGenerate(
      options,
      [&](size_t done, size_t failed, size_t total) {
        if (args.quiet) return;
        if (!reporter) {
          reporter =
              std::make_unique<ProgressReporter>("generate", total, stderr, args.log_interval);
        }
        reporter->Update(done, failed);
      },
      &ScopedStopSignals::StopSignal);
  if (reporter)
    reporter->Finish(summary.images_done + summary.images_failed, summary.images_failed);
  PrintSummary(summary);
  if (summary.interrupted_by) return kExitInterrupted;
  return summary.images_failed > 0 ? kExitSomeFailed : kExitOk;
}

}  // namespace

void AddGenerateCommand(CLI::App& app, int* status) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* command = app.add_subcommand(
      "generate",
      "Make the fused-SGM hint of every image of a split list, stereo manifest or layout into one "
      "HDF5 store");
  command->footer(LayoutListing());
  GenerateOptions& o = args->options;
  CLI::Option* kitti_root = command->add_option("--kitti-root", o.kitti_root,
                                                "KITTI raw root (holds <date>/<drive>/...)");
  command->add_option("--split", o.split_path, "split list: '<sequence> <frame> <l|r>' lines");
  CLI::Option* manifest =
      command->add_option("--manifest", o.manifest_path, "CSV of stereo pairs (see below)")
          ->excludes(kitti_root);
  std::vector<std::string> layout_names;
  for (const StereoLayoutInfo& info : StereoLayouts()) layout_names.push_back(info.name);
  command->add_option("--layout", args->layout, "a ready layout of stereo pairs (see below)")
      ->check(CLI::IsMember(layout_names))
      ->excludes(manifest);
  command->add_option("--root", args->root, "the folder --layout is found in");
  command->add_option("--sides", args->sides, "the images of each pair to make hints for")
      ->check(CLI::IsMember({"left", "right", "both"}))
      ->capture_default_str();
  command->add_option("--out", o.out_path, "the store to write (.h5)")->required();
  CLI::Option* size = command->add_option("--size", args->size, "hint resolution WIDTHxHEIGHT")
                          ->capture_default_str();
  command
      ->add_flag("--native", o.native_size,
                 "hints at the images' own size, no resize (all images of one size)")
      ->excludes(size);
  command->add_option("--sweep", args->sweep,
                      "SGBM settings BLOCKxDISPARITIES,... (default: the reference's 12, their "
                      "disparity counts scaled by hint width / 1024)");
  command
      ->add_option("--holes", args->holes,
                   "what a pixel gets where a candidate without a disparity reprojects best: "
                   "'reference' no hint (as the reference), 'never-win' the best candidate with "
                   "one (docs/hint-modes.md)")
      ->check(CLI::IsMember({"reference", "never-win"}))
      ->capture_default_str();
  command
      ->add_option("--matcher", args->matcher,
                   "SGBM code: native (ours) or opencv; the same bits (docs/matcher.md)")
      ->check(CLI::IsMember({"native", "opencv"}))
      ->capture_default_str();
  command->add_option("--threads", o.threads, "worker threads (0: all cores)")
      ->capture_default_str();
  command
      ->add_option("--in-flight", o.images_in_flight, "images in memory at once (0: 2 per thread)")
      ->capture_default_str();
  command->add_option("--deflate-level", o.deflate_level, "store compression 0..9")
      ->capture_default_str();
  command
      ->add_option("--log-interval", args->log_interval,
                   "seconds between progress lines when not on a terminal")
      ->capture_default_str();
  command->add_option("--shard", args->shard,
                      "make only shard K/N (0 <= K < N) of the split, into "
                      "<out stem>.shard-K-of-N.h5; 'off' ignores the environment. Default: from "
                      "SLURM_ARRAY_TASK_ID (array jobs) or JOB_COMPLETION_INDEX, if set");
  command->add_option("--shard-count", args->shard_count,
                      "number of shards for JOB_COMPLETION_INDEX (Kubernetes Indexed Job "
                      "completions; or set DEPTH_HINTS_SHARD_COUNT)");
  command->add_flag("--restart", o.restart,
                    "make every image again: discard the journal of an unfinished run (instead "
                    "of resuming it) or a complete store (instead of keeping it)");
  command->add_flag("--quiet", args->quiet, "no progress output");
  command->callback([args, status] { *status = Run(*args); });
}

}  // namespace depth_hints::cli
