#include <fmt/format.h>

#include <memory>
#include <optional>

#include "commands.h"
#include "dataset/input_text.h"
#include "dataset/stereo_manifest.h"
#include "eval/confidence_evaluation.h"
#include "eval/disparity_evaluation.h"
#include "eval/store_evaluation.h"

namespace depth_hints::cli {

namespace {

struct EvaluateArgs {
  std::string store;
  std::string kitti_root;
  std::string layout;
  std::string reference_hints;
  bool per_setting = false;
  bool confidence = false;
  bool json = false;
  bool csv = false;
  bool no_crop = false;
  bool quiet = false;
  CheckpointEvaluationArgs network;  // --checkpoint and its options (depth-hints-train)
};

// Prints each failed image's reason to stderr; the exit status of the evaluation: an error when
// no image was scored at all (scores of nothing are no result).
template <typename ImageEvaluations>
int ReportFailures(const ImageEvaluations& images) {
  size_t failed = 0, scored = 0, no_truth = 0, no_hint = 0;
  for (const auto& image : images) {
    scored += image.outcome == ImageOutcome::kScored;
    no_truth += image.outcome == ImageOutcome::kNoGroundTruth;
    no_hint += image.outcome == ImageOutcome::kNoHint;
    if (image.outcome != ImageOutcome::kFailed) continue;
    ++failed;
    fmt::print(stderr, "evaluate: {}: {}\n", ShortText(ToString(image.id)), image.error);
  }
  if (scored == 0) {
    fmt::print(stderr,
               "evaluate: no image was scored: of {}, {} have no ground truth, {} no hint, {} "
               "failed\n",
               images.size(), no_truth, no_hint, failed);
    return kExitError;
  }
  return failed > 0 ? kExitSomeFailed : kExitOk;
}

int EvaluateDisparity(const EvaluateArgs& args, const HintStoreReader& store, StereoLayout layout,
                      ProgressReporter* progress) {
  const std::string root = args.kitti_root.empty() ? store.source_root() : args.kitti_root;
  const DisparityEvaluation evaluation = EvaluateStoreDisparity(store, layout, root, progress);
  if (args.json) {
    fmt::print("{}\n", DisparityEvaluationJson(evaluation)
                           .dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
  } else if (args.csv) {
    fmt::print("{}", FormatDisparityEvaluationCsv(evaluation));
  } else {
    fmt::print("evaluate: {}\n{}", args.store, FormatDisparityEvaluationText(evaluation));
  }
  return ReportFailures(evaluation.images);
}

// The sparsification curves of the store's confidence.
int EvaluateConfidence(const EvaluateArgs& args, const HintStoreReader& store, StereoLayout layout,
                       ProgressReporter* progress) {
  if (args.per_setting || !args.reference_hints.empty()) {
    throw CLI::ValidationError("--confidence",
                               "--confidence scores the store's confidence, not sources: without "
                               "--per-setting and --reference-hints");
  }
  const std::string root = args.kitti_root.empty() ? store.source_root() : args.kitti_root;
  DepthProtocol protocol;
  protocol.garg_crop = !args.no_crop;
  const ConfidenceEvaluation evaluation =
      EvaluateStoreConfidence(store, layout, root, protocol, progress);
  if (args.json) {
    fmt::print("{}\n", ConfidenceJson(evaluation).dump(2));
  } else if (args.csv) {
    fmt::print("{}", FormatConfidenceCsv(evaluation));
  } else {
    fmt::print("evaluate: {}\n{}", args.store, FormatConfidenceText(evaluation));
  }
  for (const std::string& failure : evaluation.failures) {
    fmt::print(stderr, "evaluate: {}\n", failure);
  }
  return evaluation.failures.empty() ? kExitOk : kExitSomeFailed;
}

int EvaluateHints(const EvaluateArgs& args) {
  const HintStoreReader store(args.store);
  std::optional<ProgressReporter> progress;
  if (!args.quiet) progress.emplace("evaluate", store.size());
  const std::optional<StereoLayout> layout = args.layout.empty()
                                                 ? LayoutOfListing(store.split_path())
                                                 : ValueNamed<StereoLayout>(args.layout);
  if (args.confidence) {
    return EvaluateConfidence(args, store, layout.value_or(StereoLayout::kKittiRaw),
                              progress ? &*progress : nullptr);
  }
  if (layout && *layout != StereoLayout::kKittiRaw) {
    if (args.per_setting || !args.reference_hints.empty()) {
      throw CLI::ValidationError("--layout",
                                 "--per-setting and --reference-hints score against LiDAR: "
                                 "kitti-raw stores only");
    }
    return EvaluateDisparity(args, store, *layout, progress ? &*progress : nullptr);
  }
  StoreEvaluationOptions options;
  options.kitti_root = args.kitti_root;
  options.per_setting = args.per_setting;
  options.reference_hints_dir = args.reference_hints;
  options.protocol.garg_crop = !args.no_crop;
  const DepthEvaluation evaluation = EvaluateStore(store, options, progress ? &*progress : nullptr);
  if (args.json) {
    fmt::print(
        "{}\n",
        EvaluationJson(evaluation).dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
  } else if (args.csv) {
    fmt::print("{}", FormatEvaluationCsv(evaluation));
  } else {
    fmt::print("{}: {}\n{}", "evaluate", args.store, FormatEvaluationText(evaluation));
  }
  return ReportFailures(evaluation.images);
}

}  // namespace

void AddEvaluateCommand(CLI::App& app, int* status) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* command = app.add_subcommand(
      "evaluate",
      "Score a store's hints against ground truth: KITTI LiDAR (Eigen protocol: the seven depth "
      "metrics, coverage, D1) per image, per sequence and overall; for stores of the kitti-2015 "
      "and middlebury-2014 layouts their ground-truth disparity (coverage, EPE, D1 / bad-2.0)");
  command->add_option("STORE", args->store, "hint store (.h5)")->required();
  command->add_option("--kitti-root,--root", args->kitti_root,
                      "root of the images and ground truth: KITTI raw with velodyne_points and "
                      "calib_*.txt, or the layout's root (default: the store's source root)");
  command
      ->add_option("--layout", args->layout,
                   "the ground truth's layout: kitti-raw (LiDAR) or that of a layout's store "
                   "(default: the layout the store was generated from, else kitti-raw)")
      ->check(CLI::IsMember(NamesOf<StereoLayout>()));
  command->add_flag("--per-setting", args->per_setting,
                    "also score each sweep setting alone (recomputes its SGBM disparity)");
  command
      ->add_option("--reference-hints", args->reference_hints,
                   "also score the reference precompute's .npy hints in this folder "
                   "(<sequence>/image_0X/<frame>.npy)")
      ->check(CLI::ExistingDirectory);
  command->add_flag("--confidence", args->confidence,
                    "score the store's confidence (generate --keep-confidence) instead: "
                    "sparsification curves of each error, their areas (AUSE) and what a minimum "
                    "confidence keeps");
  command->add_flag("--no-crop", args->no_crop, "score the whole image, not the Garg crop");
  // Registered in both binaries so that `depth-hints evaluate --help` lists them; with
  // --checkpoint, depth-hints hands the command to depth-hints-train, which runs it.
  CheckpointEvaluationArgs* network = &args->network;
  command->add_option("--checkpoint", network->checkpoint,
                      "score this trained network's depth on the store's images instead of the "
                      "hints (stereo scale factor 5.4; runs in depth-hints-train)");
  command->add_flag("--median-scaling", network->median_scaling,
                    "with --checkpoint: per-image median scaling instead of the 5.4 factor");
  command->add_flag("--post-process", network->post_process,
                    "with --checkpoint: average with the flipped image's prediction");
  command->add_flag("--synthetic-truth", network->synthetic_truth,
                    "with --checkpoint: score against the synthetic generator's depth (overall "
                    "and thin structures) instead of LiDAR");
  command->add_flag("--quiet", args->quiet, "no progress output");
  CLI::Option* json = command->add_flag("--json", args->json, "print JSON instead of tables");
  command->add_flag("--csv", args->csv, "print CSV instead of tables")->excludes(json);
#ifdef DEPTH_HINTS_WITH_TRAINER
  command->callback([args, network, status] {
    if (!network->checkpoint.empty()) {
      network->store = args->store;
      network->kitti_root = args->kitti_root;
      network->no_crop = args->no_crop;
      network->json = args->json;
      network->csv = args->csv;
      *status = EvaluateCheckpoint(*network);
      return;
    }
#else
  command->callback([args, status] {
#endif
    *status = EvaluateHints(*args);
  });
}

}  // namespace depth_hints::cli
