#include <fmt/format.h>

#include <optional>

#include "commands.h"
#include "store/hint_store_reader.h"
#include "train/network_evaluation.h"

namespace depth_hints::cli {

int EvaluateCheckpoint(const CheckpointEvaluationArgs& args) {
  const HintStoreReader store(args.store);
  NetworkEvaluationOptions options;
  options.kitti_root = args.kitti_root.empty() ? store.source_root() : args.kitti_root;
  options.truth = args.synthetic_truth ? GroundTruthSource::kSynthetic : GroundTruthSource::kLidar;
  options.protocol.garg_crop = !args.no_crop;
  options.median_scaling = args.median_scaling;
  options.post_process = args.post_process;
  std::vector<ImageId> images;
  for (size_t row = 0; row < store.size(); ++row) {
    if (!IsBadLineId(store.record(row).id)) images.push_back(store.record(row).id);
  }
  const DepthPredictor predictor(args.checkpoint);
  std::optional<ProgressReporter> progress;
  if (!args.quiet) progress.emplace("evaluate", images.size());
  const DepthEvaluation evaluation =
      EvaluateNetwork(predictor, images, options, progress ? &*progress : nullptr);
  if (args.json) {
    fmt::print("{}\n", EvaluationJson(evaluation).dump(2));
  } else if (args.csv) {
    fmt::print("{}", FormatEvaluationCsv(evaluation));
  } else {
    fmt::print("evaluate: {} on the images of {}\n{}", args.checkpoint, args.store,
               FormatEvaluationText(evaluation));
  }
  size_t failed = 0;
  for (const ImageEvaluation& image : evaluation.images) {
    if (image.outcome != ImageOutcome::kFailed) continue;
    ++failed;
    fmt::print(stderr, "evaluate: {}: {}\n", ToString(image.id), image.error);
  }
  return failed == 0 ? kExitOk : kExitSomeFailed;
}

}  // namespace depth_hints::cli
