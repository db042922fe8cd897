// How well a store's per-pixel confidence (/hints/confidence) predicts its hints' errors: the
// sparsification curves of each error over all scored pixels of the store, pooled, against LiDAR
// (kitti-raw stores) or ground-truth disparity (kitti-2015, middlebury-2014 stores), and what is
// kept at a few confidence thresholds.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dataset/calibration.h"
#include "dataset/stereo_manifest.h"
#include "eval/depth_metrics.h"
#include "eval/sparsification.h"
#include "store/hint_store_reader.h"
#include "util/progress.h"

namespace depth_hints {

// The thresholds reported in ConfidenceEvaluation::kept.
constexpr int kReportedConfidenceThresholds[] = {1, 16, 32, 48, 64, 96, 128, 160, 192};

struct ConfidenceErrorCurve {
  std::string error;  // "abs rel", "delta >= 1.25", "EPE", "D1", "bad-2.0"
  SparsificationCurve curve;
};

// At one threshold: the pixels kept (confidence >= threshold) of the scored ones.
struct ConfidenceThresholdRow {
  int threshold = 0;
  double gt_coverage = 0.0;        // kept pixels / ground-truth pixels
  std::vector<double> mean_error;  // of the kept pixels, one per curve
};

struct ConfidenceEvaluation {
  std::string protocol;
  std::string confidence_scale;  // the store's
  size_t images_scored = 0;
  int64_t gt_pixels = 0;
  std::vector<ConfidenceErrorCurve> curves;
  std::vector<ConfidenceThresholdRow> kept;
  std::vector<std::string> failures;  // "<image>: <reason>"
};

// Throws StoreError when the store has no confidence. `layout` kitti-raw scores against LiDAR
// under `protocol` (root: KITTI raw), the others against their disparity (root: the layout's).
ConfidenceEvaluation EvaluateStoreConfidence(const HintStoreReader& store, StereoLayout layout,
                                             const std::string& root, const DepthProtocol& protocol,
                                             ProgressReporter* progress);

// The curves of one done row alone, made as EvaluateStoreConfidence makes its pooled ones;
// nullopt when the row has no ground truth under `root` (no scan, no disparity file). Throws
// StoreError when the store has no confidence, and as the reads of the hint and truth do.
std::optional<std::vector<ConfidenceErrorCurve>> EvaluateImageConfidence(
    const HintStoreReader& store, size_t row, StereoLayout layout, const std::string& root,
    const DepthProtocol& protocol, KittiCalibrationCache& calibrations);

// What the curves of `layout` are scored against, in one line (ConfidenceEvaluation::protocol).
std::string ConfidenceProtocolDescription(StereoLayout layout, const std::string& root,
                                          const DepthProtocol& protocol);

std::string FormatConfidenceText(const ConfidenceEvaluation& evaluation);
// {"protocol", "confidence_scale", "images", "curves": [{"error", "ause", "aurc", "removed",
// "error_curve", "oracle"}], "kept": [{"threshold", "gt_coverage", "<error>": ...}]}
nlohmann::json ConfidenceJson(const ConfidenceEvaluation& evaluation);
// A header, then one "curve" row per point of each curve and one "kept" row per threshold and
// error.
std::string FormatConfidenceCsv(const ConfidenceEvaluation& evaluation);

}  // namespace depth_hints
