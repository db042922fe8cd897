// The scores of many images against ground-truth depth, for one or more sources (the fused hint,
// single sweep settings, the reference's hints, a network's predictions), their summaries per
// sequence and overall, and the text, JSON and CSV reports of them.
// A summary's figures are means over its images' figures, as evaluate_depth.py averages per-image
// errors: coverage over the images with ground truth, the metrics and D1 over the images with at
// least one scored pixel.
#pragma once

#include <exception>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dataset/image_id.h"
#include "eval/depth_metrics.h"

namespace depth_hints {

enum class ImageOutcome {
  kScored,         // scored against ground truth
  kNoGroundTruth,  // the image has no ground truth (no Velodyne scan): skipped
  kNoHint,         // the store holds no hint for it (failed or pending row): skipped
  kFailed,         // an input could not be used: `error` says which and why
};

struct ImageEvaluation {
  ImageId id;
  ImageOutcome outcome = ImageOutcome::kScored;
  std::string error;
  // One entry per source of the evaluation; nullopt where that source has no map for the image.
  std::vector<std::optional<DepthScore>> scores;
};

// Runs score(), which fills `image`; if it throws, `image` is failed with the exception's
// message and keeps no scores. What the evaluators do with an input they cannot use.
template <typename Score>
void ScoreOrMarkFailed(ImageEvaluation& image, Score score) {
  try {
    score();
  } catch (const std::exception& error) {
    image.outcome = ImageOutcome::kFailed;
    image.error = error.what();
    image.scores.clear();
  }
}

struct DepthEvaluation {
  std::string protocol;              // one line describing the ground truth and protocol
  std::vector<std::string> sources;  // names, e.g. "fused", "1x64", "reference"
  std::vector<ImageEvaluation> images;
};

struct GroupSummary {
  std::string group;  // a sequence, or "overall"
  std::string source;
  size_t images = 0;         // images with ground truth and a map of this source
  size_t scored_images = 0;  // of those, with at least one scored pixel
  int64_t gt_pixels = 0;     // totals over the images
  int64_t scored_pixels = 0;
  double coverage = 0.0;  // means over images (see above); NaN without images
  DepthMetrics metrics;
  double d1 = 0.0;
};

// Per sequence (in order of first appearance), each with one summary per source.
std::vector<GroupSummary> SummarizeBySequence(const DepthEvaluation& evaluation);
// One summary per source over all images.
std::vector<GroupSummary> SummarizeOverall(const DepthEvaluation& evaluation);

// "scored", "no GT", "no hint", "failed".
const char* OutcomeName(ImageOutcome outcome);

// Readable tables: per image, per sequence, then overall; images without ground truth or hint
// and failed ones listed with the reason.
std::string FormatEvaluationText(const DepthEvaluation& evaluation);
// {"protocol", "sources", "images": [...], "sequences": [...], "overall": [...]}; NaN -> null.
nlohmann::json EvaluationJson(const DepthEvaluation& evaluation);
// One row per (image | sequence | overall, source), with a header row.
std::string FormatEvaluationCsv(const DepthEvaluation& evaluation);

}  // namespace depth_hints
