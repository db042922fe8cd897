// Scores the hints of a store made from a kitti-2015 or middlebury-2014 layout against the
// layout's ground-truth disparity (KITTI 2015 disp_occ_0 with D1, Middlebury 2014 disp0GT.pfm
// with bad-2.0), per image and pixel-weighted overall, at the ground truth's size.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dataset/stereo_manifest.h"
#include "eval/depth_evaluation.h"
#include "eval/disparity_metrics.h"
#include "store/hint_store_reader.h"
#include "util/progress.h"

namespace depth_hints {

// The ground-truth disparity (pixels, 0 = none) of `layout` in `path` (DisparityTruthPath of
// dataset/stereo_manifest.h), as LayoutTruthOf says; throws GroundTruthError, and
// std::invalid_argument for kitti-raw.
cv::Mat ReadDisparityTruth(StereoLayout layout, const std::string& path);

// LayoutTruthOf's rule: KITTI 2015's D1 for kitti-2015, Middlebury's bad-2.0 for
// middlebury-2014; throws std::invalid_argument for kitti-raw.
BadPixelRule BadPixelRuleOf(StereoLayout layout);

struct DisparityImageEvaluation {
  ImageId id;
  ImageOutcome outcome = ImageOutcome::kScored;
  std::string error;  // why it was not scored (kNoGroundTruth, kNoHint, kFailed)
  DisparityScore score;
};

struct DisparityEvaluation {
  std::string protocol;  // one line: ground truth, rule, size
  BadPixelRule rule;
  std::vector<DisparityImageEvaluation> images;
  // Over the scored images' pixels: coverage = scored / gt pixels, EPE and bad share per scored
  // pixel (NaN when nothing was scored).
  DisparityScore Overall() const;
};

// Streams over the store; an image whose ground truth cannot be read is kFailed with the reason,
// the others go on. `progress` may be null. Throws std::invalid_argument for kitti-raw.
DisparityEvaluation EvaluateStoreDisparity(const HintStoreReader& store, StereoLayout layout,
                                           const std::string& root, ProgressReporter* progress);

std::string FormatDisparityEvaluationText(const DisparityEvaluation& evaluation);
// {"protocol", "rule", "images": [...], "overall": {...}}; NaN -> null.
nlohmann::json DisparityEvaluationJson(const DisparityEvaluation& evaluation);
// One row per image and one "overall" row, with a header row.
std::string FormatDisparityEvaluationCsv(const DisparityEvaluation& evaluation);

}  // namespace depth_hints
