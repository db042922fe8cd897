#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.h"
#include "dataset/input_text.h"
#include "dataset/stereo_manifest.h"
#include "fusion/cross_check.h"
#include "pipeline/generate_check.h"
#include "pipeline/generate_pipeline.h"
#include "pipeline/stop_signals.h"
#include "stereo/sgbm_sweep.h"
#include "store/hint_store_reader.h"
#include "store/store_attributes.h"
#include "util/output_file.h"
#include "util/progress.h"

namespace depth_hints::cli {
namespace {

struct GenerateArgs {
  GenerateOptions options;
  std::string size = "1024x320";
  std::string layout;
  std::string root;
  std::string sides = "both";
  std::string image_ext = "auto";
  std::string sweep;
  std::string holes = "reference";
  std::string confidence_signal = NameOf(ConfidenceSignal::kCombinedHole);
  std::optional<int> min_confidence;  // default: kDefaultMinConfidence, of cross-check its own
  std::optional<float> cross_check;
  std::string matcher = NameOf(kDefaultMatcher);
  std::string codec = NameOf(StoreCodec::kDeflate);
  std::string shard;    // "K/N", "off", or empty: from the environment
  int shard_count = 0;  // for JOB_COMPLETION_INDEX
  double log_interval = 30.0;
  bool quiet = false;
  bool check = false;
};

// Where generate records how fast this machine made hints, for --check's estimates:
// $XDG_CACHE_HOME/depth-hints (or ~/.cache/depth-hints)/generate_speed.json; none when neither
// is set to an absolute path (no shared folder such as /tmp stands in).
std::optional<std::filesystem::path> SpeedRecordPath() {
  for (const auto& [variable, below] : {std::pair{"XDG_CACHE_HOME", ""}, {"HOME", ".cache"}}) {
    const char* value = std::getenv(variable);
    if (value == nullptr || *value == '\0' || *value != '/') continue;
    return std::filesystem::path(value) / below / "depth-hints" / "generate_speed.json";
  }
  return std::nullopt;
}

// What a speed record holds, read back.
struct SpeedRecord {
  double seconds_per_image = 0, store_bytes_per_image = 0;
  int images = 0, width = 0, height = 0, sgbm_runs = 0;
};

// The speed record at `path` (not followed when a symbolic link); nullopt when there is none;
// throws std::runtime_error saying why when it is not a speed record.
std::optional<SpeedRecord> ReadSpeedRecord(const std::filesystem::path& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0 && errno == ENOENT) return std::nullopt;
  if (fd < 0) {
    throw std::runtime_error(errno == ELOOP
                                 ? "it is a symbolic link, which is not followed"
                                 : fmt::format("cannot read it: {}", std::strerror(errno)));
  }
  std::string text;
  char buffer[4096];
  ssize_t size = 0;
  constexpr size_t kMaxRecordBytes = 1 << 16;
  while (text.size() <= kMaxRecordBytes && (size = read(fd, buffer, sizeof buffer)) > 0) {
    text.append(buffer, static_cast<size_t>(size));
  }
  close(fd);
  const nlohmann::json json = nlohmann::json::parse(text, nullptr, false);
  SpeedRecord record;
  try {
    if (!json.is_object()) throw std::runtime_error("not a JSON object");
    record.seconds_per_image = json.at("seconds_per_image").get<double>();
    record.store_bytes_per_image = json.value("store_bytes_per_image", 0.0);
    record.images = json.value("images", 0);
    record.width = json.at("width").get<int>();
    record.height = json.at("height").get<int>();
    record.sgbm_runs = json.at("sgbm_runs").get<int>();
  } catch (const nlohmann::json::exception& error) {
    throw std::runtime_error(error.what());
  }
  if (!(record.seconds_per_image > 0) || record.width <= 0 || record.height <= 0 ||
      record.sgbm_runs <= 0) {
    throw std::runtime_error("its values are not a speed (none may be 0 or negative)");
  }
  return record;
}

// Records the speed of a run that made images (best effort: a cache that cannot be written
// only costs --check its estimate, said in one line).
void RecordSpeed(const GenerateSummary& s, const GenerateOptions& options) {
  const size_t made = s.images_done - s.images_resumed;
  if (made == 0 || s.interrupted_by || s.store_bytes == 0) return;
  const std::optional<std::filesystem::path> path = SpeedRecordPath();
  if (!path) return;
  const HintStoreReader store(s.store_path);
  const StoreAttributes& attributes = store.attributes();
  const nlohmann::json record = {
      {"seconds_per_image", s.run_seconds / made},
      {"images", made},
      {"width", attributes.camera.width},
      {"height", attributes.camera.height},
      {"sgbm_runs", PlanSweep(attributes.sweep).setting_of_run.size()},
      {"threads", options.threads},
      // An image's hint, and the index and metadata shared by every row (failed ones too):
      // a store of 18 images of a 39,810-row split is mostly index.
      {"store_bytes_per_image",
       static_cast<double>(s.hint_bytes) / s.images_done +
           static_cast<double>(s.store_bytes - s.hint_bytes) / s.images_total}};
  OutputRule rule;
  rule.job = "generate's speed record";
  rule.made_for_job = [](const std::string& existing) {
    try {
      return ReadSpeedRecord(existing).has_value();
    } catch (const std::runtime_error&) {
      return false;
    }
  };
  try {
    std::error_code ignored;
    std::filesystem::create_directories(path->parent_path(), ignored);
    WriteOutputFile(path->string(), record.dump(2) + "\n", rule);
  } catch (const OutputError& error) {
    fmt::print(stderr, "generate: note: the speed is not recorded for --check: {}\n", error.what());
  }
}

std::string Megabytes(double bytes) { return fmt::format("{:.1f} MB", bytes / 1e6); }

int RunCheck(const GenerateOptions& options) {
  const InputCheck check = CheckInputs(options);
  fmt::print("generate --check: {} of {} images present, {} missing or unreadable\n", check.present,
             check.present + check.missing, check.missing);
  if (check.skipped > 0) {
    fmt::print("generate --check: --skip-missing leaves out {} lines whose images are not there\n",
               check.skipped);
  }
  for (const InputCheck::Group& group : check.groups) {
    fmt::print("  {:<48} {:>7} present {:>7} missing\n", group.name, group.present, group.missing);
  }
  constexpr size_t kListed = 20;
  for (size_t i = 0; i < std::min(kListed, check.problems.size()); ++i) {
    fmt::print("  missing: {}: {}\n", check.problems[i].image, check.problems[i].reason);
  }
  if (check.problems.size() > kListed) {
    fmt::print("  ... and {} more\n", check.problems.size() - kListed);
  }
  if (check.present == 0) {
    fmt::print("generate --check: no image found{}\n", SuggestedRootText(check.suggested_root));
    return kExitError;
  }
  if (check.missing > check.present && !options.shard) {
    fmt::print(
        "generate --check: most images are missing: --skip-missing makes a store of the present "
        "ones (or keep them as failed rows, and --retry-failed makes them once they are there)\n");
  }
  if (check.source_size) {
    fmt::print(
        "  images       {}x{} on disk (header of the first), hints {}x{}, {} SGBM runs "
        "each\n",
        check.source_size->width, check.source_size->height, check.hint_size.width,
        check.hint_size.height, check.distinct_runs);
  }
  const double pixels = static_cast<double>(check.hint_size.area());
  const std::optional<std::filesystem::path> record_path = SpeedRecordPath();
  std::optional<SpeedRecord> record;
  std::string no_record =
      "no speed record: neither XDG_CACHE_HOME nor HOME is set to an absolute path";
  if (record_path) {
    no_record = fmt::format(
        "no generate has been timed on this machine yet (a run records its speed in {})",
        record_path->string());
    try {
      record = ReadSpeedRecord(*record_path);
    } catch (const std::runtime_error& error) {
      no_record = fmt::format(
          "the speed record {} is not one, so it is not used ({}); remove it to let generate "
          "record its speed there",
          record_path->string(), error.what());
    }
  }
  if (record) {
    const double recorded_pixels = static_cast<double>(record->width) * record->height;
    const double work = pixels * check.distinct_runs / (recorded_pixels * record->sgbm_runs);
    const double seconds = check.present * record->seconds_per_image * work;
    fmt::print(
        "  time         about {} on this machine: the last generate here made {} images "
        "of {}x{} at {:.2f} s each with {} SGBM runs (recorded in {}), scaled by pixels "
        "and runs\n",
        FormatDuration(seconds), record->images, record->width, record->height,
        record->seconds_per_image, record->sgbm_runs, record_path->string());
    fmt::print(
        "  store        about {} ({:.0f} KB per image, as the last store made here, "
        "scaled by pixels)\n",
        Megabytes(check.present * record->store_bytes_per_image * pixels / recorded_pixels),
        record->store_bytes_per_image * pixels / recorded_pixels / 1e3);
  } else {
    // 331 KB per 1024x320 image on the shared KITTI frames: about 1 byte per pixel.
    fmt::print("  time         unknown: {}\n", no_record);
    fmt::print("  store        about {} (about 1 byte per hint pixel, as on KITTI frames)\n",
               Megabytes(check.present * pixels * 331e3 / (1024.0 * 320.0)));
  }
  fmt::print("  room needed  about twice the store while it is made (journal plus store)\n");
  return kExitOk;
}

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
  if (s.was_complete && s.failed_now_makeable > 0) {
    fmt::print(
        "generate: {} was already complete for this job and is kept as it is; {} of its {} "
        "failed images can be made now: --retry-failed makes them, keeping its done images\n",
        s.store_path, s.failed_now_makeable, s.images_failed);
  } else if (s.was_complete) {
    fmt::print(
        "generate: {} was already complete for this job and is kept as it is{} (--restart "
        "makes it again)\n",
        s.store_path,
        s.images_failed > 0
            ? fmt::format("; its {} failed images are still missing or unreadable", s.images_failed)
            : "");
  }
  if (!s.skipped_list_path.empty()) {
    fmt::print(
        "generate: {} lines left out by --skip-missing (their images are not there), "
        "listed in {}\n",
        s.lines_skipped, s.skipped_list_path);
  }
  if (s.journal_entries_dropped > 0) {
    fmt::print(
        "generate: {} damaged entries of {} were dropped and their images made again; its {} "
        "whole entries, those after them too, were kept\n",
        s.journal_entries_dropped, s.journal_path, s.images_resumed);
  }
  if (s.interrupted_by) {
    fmt::print(
        "generate: stopped by {}: the {} images made so far are kept in {}; {} are not "
        "made yet: run the same command again to make them\n",
        SignalName(s.interrupted_by), s.images_done, s.journal_path,
        s.images_total - s.images_done - s.images_failed);
  }
  // A store of a few images of a long split is mostly its index: the hints' share is said apart
  // when this run assembled the store (a kept store's is not measured).
  std::string size = fmt::format("{:.1f} MB", s.store_bytes / 1e6);
  if (s.hint_bytes > 0 && s.images_done > 0) {
    const uint64_t index_bytes = s.store_bytes - std::min(s.hint_bytes, s.store_bytes);
    size += fmt::format(", {:.0f} KB per image", s.hint_bytes / 1e3 / s.images_done);
    if (index_bytes * 10 > s.store_bytes && index_bytes >= 1'000'000) {
      size += fmt::format(", plus {:.1f} MB of index for its {} rows", index_bytes / 1e6,
                          s.images_total);
    }
  }
  fmt::print("  store        {} ({})\n", s.store_path, size);
  fmt::print("  coverage     {:.4f} mean share of pixels with a hint\n", s.mean_coverage);
  if (!s.was_complete) {  // a kept store: this run made nothing, so it has no speed
    fmt::print(
        "  speed        {:.2f} images/s (the {} images this run finished, made or failed, "
        "in {}; not the {} whose images are missing or unreadable); {} wall\n",
        s.images_per_second, s.images_done - s.images_resumed + s.images_failed - s.images_unread,
        FormatDuration(s.run_seconds), s.images_unread, FormatDuration(s.wall_seconds));
    fmt::print(
        "  stage time   read {:.1f}s  match {:.1f}s  fuse {:.1f}s  encode {:.1f}s  "
        "write {:.1f}s (summed over threads)\n",
        t.read, t.match, t.fuse, t.encode, t.write);
  }
  fmt::print("  peak memory  {:.0f} MiB\n", s.peak_memory_mib);
  constexpr size_t kListed = 20;
  for (size_t i = 0; i < std::min(kListed, s.failures.size()); ++i) {
    fmt::print("  failed: {}: {}\n", ShortText(s.failures[i].image),
               ShortText(s.failures[i].reason, 500));
  }
  if (s.images_failed > kListed) {
    fmt::print(
        "  ... and {} more failures: the store's index holds all, the summary JSON the first "
        "{}\n",
        s.images_failed - kListed, std::min(s.images_failed, kListedFailures));
  }
}

// The layouts, one per line, for --help.
std::string LayoutListing() {
  std::string listing = "Layouts (--layout NAME --root DIR):\n";
  for (const NamedValue<StereoLayout>& info : RegistryOf<StereoLayout>()) {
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
    const std::optional<StereoLayout> layout = ValueNamed<StereoLayout>(args.layout);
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
  options.image_extension = RequireValueNamed<ImageExtension>(args.image_ext, "--image-ext");
  if (options.image_extension != ImageExtension::kAuto && !split_listed) {
    throw CLI::ValidationError("--image-ext",
                               "chooses among a KITTI raw tree's images (--kitti-root); a "
                               "manifest or layout names its files itself");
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
  const HoleRule rule = RequireValueNamed<HoleRule>(args.holes, "--holes");
  const bool cross_check_rule = rule == HoleRule::kCrossCheck;
  options.fusion.holes = {
      rule, args.min_confidence.value_or(cross_check_rule ? kDefaultCrossCheckMinConfidence
                                                          : kDefaultMinConfidence)};
  options.cross_check_pixels =
      args.cross_check.value_or(cross_check_rule ? kDefaultCrossCheckPixels : 0.0f);
  if (options.cross_check_pixels > 0 && !options.extra_candidates.empty()) {
    throw CLI::ValidationError("--extra-candidates",
                               "the cross-check (--cross-check, --holes cross-check) fuses the "
                               "sweep alone: give one or the other");
  }
  options.fusion.confidence_signal =
      RequireValueNamed<ConfidenceSignal>(args.confidence_signal, "--confidence-signal");
  options.matcher = RequireValueNamed<MatcherKind>(args.matcher, "matcher");
  options.codec = RequireValueNamed<StoreCodec>(args.codec, "--codec");
  options.tool_version = DEPTH_HINTS_VERSION;
  if (args.check) return RunCheck(options);
  options.shard = ChooseShard(args);

  std::unique_ptr<ProgressReporter> reporter;
  std::atomic<int> in_flight{0};
  const ScopedStopSignals stop_signals("generate", "images", &in_flight);
  const GenerateSummary summary = RunGenerate(
      options,
      [&](size_t done, size_t failed, size_t total) {
        if (args.quiet) return;
        if (!reporter) {
          // The first call comes before the first image, with the images of earlier runs.
          reporter = std::make_unique<ProgressReporter>("generate", total, stderr,
                                                        args.log_interval, done);
          return;
        }
        reporter->Update(done, failed);
      },
      &ScopedStopSignals::StopSignal, &in_flight);
  if (reporter) {
    reporter->Finish(summary.images_done + summary.images_failed, summary.images_failed,
                     summary.images_per_second);
  }
  PrintSummary(summary);
  RecordSpeed(summary, options);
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
  AddChoiceOption<ImageExtension>(command, "--image-ext", &args->image_ext,
                                  "which KITTI images to read (the file read is recorded per row; "
                                  "inspect shows it)")
      ->capture_default_str();
  CLI::Option* manifest =
      command->add_option("--manifest", o.manifest_path, "CSV of stereo pairs (see below)")
          ->excludes(kitti_root);
  command->add_option("--layout", args->layout, "a ready layout of stereo pairs (see below)")
      ->check(CLI::IsMember(NamesOf<StereoLayout>()))
      ->excludes(manifest);
  command->add_option("--root", args->root, "the folder --layout is found in");
  command->add_option("--sides", args->sides, "the images of each pair to make hints for")
      ->check(CLI::IsMember({"left", "right", "both"}))
      ->capture_default_str();
  command->add_option("--out", o.out_path, "the store to write (.h5)")
      ->required()
      ->check(InExistingFolder());
  CLI::Option* size = command->add_option("--size", args->size, "hint resolution WIDTHxHEIGHT")
                          ->capture_default_str();
  command
      ->add_flag("--native", o.native_size,
                 "hints at the images' own size, no resize (all images of one size)")
      ->excludes(size);
  command->add_option("--sweep", args->sweep,
                      "SGBM settings BLOCKxDISPARITIES,... (default: the reference's 12, their "
                      "disparity counts scaled by hint width / 1024)");
  AddChoiceOption<HoleRule>(command, "--holes", &args->holes,
                            "what a pixel gets where a candidate without a disparity reprojects "
                            "best (docs/hint-modes.md)")
      ->capture_default_str();
  CLI::Option* extra_candidates =
      command
          ->add_option("--extra-candidates", o.extra_candidates,
                       "folder of one more candidate per image, fused with the sweep's: "
                       "DIR/<sequence>/image_02|image_03/<frame>.png (16-bit, disparity x 256), "
                       ".npy (float32) or .pfm, the base view's disparity (docs/hint-modes.md)")
          ->check(CLI::ExistingDirectory);
  command
      ->add_flag("--no-sweep", o.no_sweep,
                 "no SGBM sweep: the extra candidate alone, through the same hole rule and "
                 "confidence")
      ->needs(extra_candidates);
  command->add_flag("--keep-confidence", o.fusion.keep_confidence,
                    "also store each pixel's confidence (/hints/confidence, uint8, 0 = no hint, "
                    "1..255 higher = more likely right)");
  AddChoiceOption<ConfidenceSignal>(
      command, "--confidence-signal", &args->confidence_signal,
      "what the confidence is made from (docs/hint-modes.md has the curves)")
      ->capture_default_str();
  command
      ->add_option("--min-confidence", args->min_confidence,
                   "with --holes confidence or cross-check: no hint where the confidence is "
                   "below this (default: " +
                       std::to_string(kDefaultMinConfidence) + ", with cross-check " +
                       std::to_string(kDefaultCrossCheckMinConfidence) + ")")
      ->check(CLI::Range(1, 255));
  command
      ->add_option("--cross-check", args->cross_check,
                   "PX: drop hints that disagree by more than PX pixels with the other view's "
                   "hint at the matched pixel, where the frame's other side is in the job "
                   "(default with --holes cross-check: " +
                       fmt::format("{:g}", kDefaultCrossCheckPixels) + "; docs/hint-modes.md)")
      ->check(CLI::Range(0.0, 1000.0));
  AddChoiceOption<MatcherKind>(command, "--matcher", &args->matcher, "SGBM code (docs/matcher.md)")
      ->capture_default_str();
  command->add_option("--threads", o.threads, "worker threads (0: all cores)")
      ->check(CountOrZero("all cores"))
      ->capture_default_str();
  command
      ->add_option("--in-flight", o.pairs_in_flight,
                   "stereo pairs in memory at once, each making the sides of it the split lists "
                   "(0: 2 per thread)")
      ->check(CountOrZero("2 per thread"))
      ->capture_default_str();
  command->add_option("--deflate-level", o.deflate_level, "store compression 0..9")
      ->capture_default_str();
  AddChoiceOption<StoreCodec>(command, "--codec", &args->codec,
                              "compression of the disparity (docs/store-format.md)")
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
  AddOverwriteOption(command, &o.overwrite);
  command->add_flag("--restart", o.restart,
                    "make every image again: discard the journal of an unfinished run (instead "
                    "of resuming it) or a complete store (instead of keeping it)");
  command
      ->add_flag("--retry-failed", o.retry_failed,
                 "make only the failed rows again (after adding the missing images, say): of a "
                 "complete store of this job, whose done rows are kept as they are, or of its "
                 "journal")
      ->excludes("--restart");
  command->add_flag("--skip-missing", o.skip_missing,
                    "leave out the lines whose images are not there at all (a dataset still "
                    "downloading): a store of the present frames, the lines left out listed in "
                    "<out stem>.skipped.txt; not with --shard (use split --intersect)");
  command->add_flag("--check", args->check,
                    "read only folder listings and image headers: print per sequence the images "
                    "present and missing, the time (from the speed generate measured on this "
                    "machine) and store size; exit 1 when no image is found");
  command->add_flag("--quiet", args->quiet, "no progress output");
  command->callback([args, status] { *status = Run(*args); });
}

}  // namespace depth_hints::cli
