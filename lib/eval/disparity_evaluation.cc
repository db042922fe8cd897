#include "eval/disparity_evaluation.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "dataset/csv.h"
#include "eval/layout_truth.h"
#include "eval/report_fields.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

DisparityImageEvaluation Evaluate(const HintStoreReader& store, size_t row, StereoLayout layout,
                                  const std::string& root) {
  const ImageRecord& record = store.record(row);
  DisparityImageEvaluation image;
  image.id = record.id;
  if (record.status != ImageStatus::kDone) {
    image.outcome = ImageOutcome::kNoHint;
    image.error = record.error.empty() ? "not generated" : record.error;
    return image;
  }
  const std::optional<std::string> path = DisparityTruthPath(layout, root, record.id);
  std::error_code error;
  if (!path || !fs::exists(*path, error)) {
    image.outcome = ImageOutcome::kNoGroundTruth;
    image.error = path ? "no " + *path : "the layout has no ground truth for right images";
    return image;
  }
  try {
    const cv::Mat truth = ReadDisparityTruth(layout, *path);
    if (truth.size() != cv::Size(record.source_width, record.source_height)) {
      throw std::runtime_error(fmt::format("{}: the ground truth is {}x{} but the image {}x{}",
                                           *path, truth.cols, truth.rows, record.source_width,
                                           record.source_height));
    }
    image.score =
        ScoreDisparity(store.ReadDisparity(row, truth.size()), truth, BadPixelRuleOf(layout));
  } catch (const std::exception& failure) {
    image.outcome = ImageOutcome::kFailed;
    image.error = failure.what();
  }
  return image;
}

std::string Figure(double value, const char* format_text) {
  return std::isfinite(value) ? fmt::format(fmt::runtime(format_text), value) : "-";
}

}  // namespace

BadPixelRule BadPixelRuleOf(StereoLayout layout) { return LayoutTruthOf(layout).rule; }

cv::Mat ReadDisparityTruth(StereoLayout layout, const std::string& path) {
  return LayoutTruthOf(layout).read(path);
}

DisparityScore DisparityEvaluation::Overall() const {
  DisparityScore overall;
  double error_sum = 0.0, bad_sum = 0.0;
  for (const DisparityImageEvaluation& image : images) {
    if (image.outcome != ImageOutcome::kScored) continue;
    overall.gt_pixels += image.score.gt_pixels;
    overall.scored_pixels += image.score.scored_pixels;
    if (image.score.scored_pixels == 0) continue;
    error_sum += image.score.epe * static_cast<double>(image.score.scored_pixels);
    bad_sum += image.score.bad * static_cast<double>(image.score.scored_pixels);
  }
  const double scored = static_cast<double>(overall.scored_pixels);
  overall.coverage = Coverage(overall.scored_pixels, overall.gt_pixels);
  overall.epe = overall.scored_pixels > 0 ? error_sum / scored : kNaN;
  overall.bad = overall.scored_pixels > 0 ? bad_sum / scored : kNaN;
  return overall;
}

DisparityEvaluation EvaluateStoreDisparity(const HintStoreReader& store, StereoLayout layout,
                                           const std::string& root, ProgressReporter* progress) {
  if (layout == StereoLayout::kKittiRaw) {
    throw std::invalid_argument("kitti-raw has LiDAR ground truth, not disparity");
  }
  DisparityEvaluation evaluation;
  evaluation.rule = BadPixelRuleOf(layout);
  evaluation.protocol = fmt::format(
      "Ground truth: {} under {}; hints as disparity in pixels of the ground truth's size; "
      "coverage, EPE and {} over the pixels with ground truth",
      LayoutTruthOf(layout).description, root, evaluation.rule.Name());
  size_t failed = 0;
  for (size_t row = 0; row < store.size(); ++row) {
    evaluation.images.push_back(Evaluate(store, row, layout, root));
    failed += evaluation.images.back().outcome == ImageOutcome::kFailed;
    if (progress) progress->Update(row + 1, failed);
  }
  if (progress) progress->Finish(store.size(), failed);
  return evaluation;
}

std::string FormatDisparityEvaluationText(const DisparityEvaluation& evaluation) {
  size_t name_width = 7;
  for (const DisparityImageEvaluation& image : evaluation.images) {
    name_width = std::max(name_width, ToString(image.id).size());
  }
  const std::string bad = evaluation.rule.Name();
  std::string text = evaluation.protocol + "\n\n";
  text += fmt::format("{:<{}} {:>10} {:>9} {:>8} {:>7}\n", "image", name_width, "gt pixels",
                      "coverage", bad, "EPE px");
  const auto row = [&](const std::string& name, const DisparityScore& score) {
    return fmt::format("{:<{}} {:>10} {:>9} {:>8} {:>7}\n", name, name_width, score.gt_pixels,
                       Figure(score.coverage, "{:.4f}"), Figure(score.bad, "{:.4f}"),
                       Figure(score.epe, "{:.3f}"));
  };
  std::string skipped;
  for (const DisparityImageEvaluation& image : evaluation.images) {
    if (image.outcome == ImageOutcome::kScored) {
      text += row(ToString(image.id), image.score);
    } else {
      skipped += fmt::format("  {} ({}): {}\n", ToString(image.id), OutcomeName(image.outcome),
                             image.error);
    }
  }
  text += row("overall", evaluation.Overall());
  if (!skipped.empty()) text += "\nnot scored:\n" + skipped;
  return text;
}

nlohmann::json DisparityEvaluationJson(const DisparityEvaluation& evaluation) {
  const auto figures = [](const DisparityScore& score) {
    return nlohmann::json{{"gt_pixels", score.gt_pixels},
                          {"scored_pixels", score.scored_pixels},
                          {"coverage", JsonNumber(score.coverage)},
                          {"bad", JsonNumber(score.bad)},
                          {"epe", JsonNumber(score.epe)}};
  };
  nlohmann::json json{{"protocol", evaluation.protocol}, {"rule", evaluation.rule.Name()}};
  json["images"] = nlohmann::json::array();
  for (const DisparityImageEvaluation& image : evaluation.images) {
    nlohmann::json entry{{"image", ToString(image.id)}, {"outcome", OutcomeName(image.outcome)}};
    if (image.outcome == ImageOutcome::kScored) {
      entry["score"] = figures(image.score);
    } else {
      entry["error"] = image.error;
    }
    json["images"].push_back(std::move(entry));
  }
  json["overall"] = figures(evaluation.Overall());
  return json;
}

std::string FormatDisparityEvaluationCsv(const DisparityEvaluation& evaluation) {
  std::string csv =
      fmt::format("level,image,outcome,gt_pixels,scored_pixels,coverage,{},epe,error\n",
                  evaluation.rule.Name());
  const auto number = [](double value) {
    return std::isfinite(value) ? fmt::format("{}", value) : std::string();
  };
  const auto add = [&](const char* level, const std::string& name, const char* outcome,
                       const DisparityScore& score, const std::string& error) {
    csv += fmt::format("{},{},{},{},{},{},{},{},{}\n", level, CsvField(name), outcome,
                       score.gt_pixels, score.scored_pixels, number(score.coverage),
                       number(score.bad), number(score.epe), CsvField(error));
  };
  for (const DisparityImageEvaluation& image : evaluation.images) {
    const bool scored = image.outcome == ImageOutcome::kScored;
    add("image", ToString(image.id), OutcomeName(image.outcome),
        scored ? image.score : DisparityScore{0, 0, kNaN, kNaN, kNaN}, image.error);
  }
  add("overall", "", "scored", evaluation.Overall(), "");
  return csv;
}

}  // namespace depth_hints
