#include "pipeline/evaluation_tables.h"

#include <fmt/format.h>

#include "dataset/stereo_manifest.h"
#include "eval/depth_evaluation.h"
#include "eval/disparity_evaluation.h"
#include "eval/store_evaluation.h"

namespace depth_hints {
namespace {

std::string Number(double value) { return fmt::format("{:.4f}", value); }

std::vector<ReportTable> LidarTables(const HintStoreReader& store, const std::string& root) {
  StoreEvaluationOptions options;
  options.kitti_root = root;
  const DepthEvaluation evaluation = EvaluateStore(store, options, nullptr);
  ReportTable table;
  table.title = "Accuracy against LiDAR";
  table.note = evaluation.protocol + " (as depth-hints evaluate prints it).";
  table.columns = {"sequence", "images", "coverage", "abs rel",
                   "sq rel",   "rmse",   "rmse log", "d<1.25"};
  std::vector<GroupSummary> groups = SummarizeBySequence(evaluation);
  for (const GroupSummary& overall : SummarizeOverall(evaluation)) groups.push_back(overall);
  for (const GroupSummary& group : groups) {
    if (group.scored_images == 0) continue;
    const DepthMetrics& m = group.metrics;
    table.rows.push_back({group.group, std::to_string(group.scored_images), Number(group.coverage),
                          Number(m.abs_rel), Number(m.sq_rel), Number(m.rmse), Number(m.rmse_log),
                          Number(m.a1)});
  }
  if (table.rows.empty()) {
    table.columns = {"result"};
    table.rows = {{"no image has a Velodyne scan under " + root + ": nothing was scored"}};
  }
  return {table};
}

std::vector<ReportTable> DisparityTables(const HintStoreReader& store, StereoLayout layout,
                                         const std::string& root) {
  const DisparityEvaluation evaluation = EvaluateStoreDisparity(store, layout, root, nullptr);
  ReportTable table;
  table.title = "Accuracy against the ground-truth disparity";
  table.note = evaluation.protocol + " (as depth-hints evaluate prints it).";
  const std::string bad = BadPixelRuleOf(layout).Name();
  table.columns = {"image", "coverage", "EPE (px)", bad};
  for (const DisparityImageEvaluation& image : evaluation.images) {
    if (image.outcome != ImageOutcome::kScored) continue;
    table.rows.push_back({ToString(image.id), Number(image.score.coverage), Number(image.score.epe),
                          Number(image.score.bad)});
  }
  if (table.rows.empty()) {
    table.columns = {"result"};
    table.rows = {{"no image has ground truth under " + root + ": nothing was scored"}};
  } else {
    const DisparityScore overall = evaluation.Overall();
    table.rows.push_back(
        {"overall", Number(overall.coverage), Number(overall.epe), Number(overall.bad)});
  }
  return {table};
}

}  // namespace

std::vector<ReportTable> EvaluationTables(const HintStoreReader& store, const std::string& root) {
  const StereoLayout layout = LayoutOfListing(store.split_path()).value_or(StereoLayout::kKittiRaw);
  switch (layout) {
    case StereoLayout::kKittiRaw:
      return LidarTables(store, root);
    case StereoLayout::kKitti2015:
    case StereoLayout::kMiddlebury2014:
      return DisparityTables(store, layout, root);
  }
  return {};
}

}  // namespace depth_hints
