#include "eval/confidence_evaluation.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "dataset/calibration.h"
#include "eval/disparity_evaluation.h"
#include "eval/lidar_ground_truth.h"
#include "eval/masked_pixels.h"
#include "eval/store_evaluation.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

// Pixels of all images, one sample list per error.
struct Collected {
  std::vector<std::vector<ConfidenceSample>> samples;
  int64_t gt_pixels = 0;
  size_t images = 0;
};

// LiDAR: abs rel and delta >= 1.25 of each pixel with ground truth and a hint. False when the
// image has no scan.
bool CollectLidar(const HintStoreReader& store, size_t row, const std::string& root,
                  const DepthProtocol& protocol, KittiCalibrationCache& calibrations,
                  Collected* out) {
  const ImageRecord& record = store.record(row);
  const std::optional<LidarGroundTruth> truth =
      LoadLidarGroundTruth(root, record.id, calibrations.OfSequence(record.id.sequence));
  if (!truth) return false;
  const cv::Size size = truth->depth.size();
  const cv::Mat depth =
      ConvertDepthDisparity(store.ReadDisparity(row, size), truth->focal_baseline);
  const cv::Mat confidence = store.ReadConfidence(row, size);
  const cv::Mat mask = EvaluationMask(truth->depth, protocol);
  out->gt_pixels += cv::countNonZero(mask);
  ++out->images;
  ForEachMaskedPixel(depth, truth->depth, mask, [&](int x, int y, float predicted, float gt) {
    if (!(predicted > 0)) return;
    if (protocol.clamp_predictions) {
      predicted = std::min(protocol.max_depth, std::max(protocol.min_depth, predicted));
    }
    const uint8_t c = confidence.at<uint8_t>(y, x);
    out->samples[0].push_back({c, std::fabs(gt - predicted) / gt});
    out->samples[1].push_back({c, std::max(gt / predicted, predicted / gt) >= 1.25f ? 1.f : 0.f});
  });
  return true;
}

// Disparity: EPE and the layout's bad-pixel indicator. False when the image has no ground truth.
bool CollectDisparity(const HintStoreReader& store, size_t row, StereoLayout layout,
                      const std::string& root, Collected* out) {
  const ImageRecord& record = store.record(row);
  const std::optional<std::string> path = DisparityTruthPath(layout, root, record.id);
  std::error_code error;
  if (!path || !fs::exists(*path, error)) return false;
  const cv::Mat truth = ReadDisparityTruth(layout, *path);
  const cv::Mat disparity = store.ReadDisparity(row, truth.size());
  const cv::Mat confidence = store.ReadConfidence(row, truth.size());
  const BadPixelRule rule = BadPixelRuleOf(layout);
  const cv::Mat mask = truth > 0;
  out->gt_pixels += cv::countNonZero(mask);
  ++out->images;
  ForEachMaskedPixel(disparity, truth, mask, [&](int x, int y, float predicted, float gt) {
    if (!(predicted > 0) || !std::isfinite(gt)) return;
    const uint8_t c = confidence.at<uint8_t>(y, x);
    const float e = std::fabs(predicted - gt);
    out->samples[0].push_back({c, e});
    out->samples[1].push_back({c, e > rule.pixels && e > rule.relative * gt ? 1.f : 0.f});
  });
  return true;
}

// The errors scored under `layout`, one sample list each.
std::vector<std::string> ErrorNames(StereoLayout layout) {
  if (layout == StereoLayout::kKittiRaw) return {"abs rel", "delta >= 1.25"};
  return {"EPE", BadPixelRuleOf(layout).Name()};
}

bool Collect(const HintStoreReader& store, size_t row, StereoLayout layout, const std::string& root,
             const DepthProtocol& protocol, KittiCalibrationCache& calibrations, Collected* out) {
  if (layout == StereoLayout::kKittiRaw) {
    return CollectLidar(store, row, root, protocol, calibrations, out);
  }
  return CollectDisparity(store, row, layout, root, out);
}

void RequireConfidence(const HintStoreReader& store) {
  if (!store.HasConfidence()) {
    throw StoreError(fmt::format(
        "{}: the store has no /hints/confidence: make it with generate --keep-confidence",
        store.path()));
  }
}

std::string Figure(double value) {
  return std::isfinite(value) ? fmt::format("{:.4f}", value) : "-";
}

}  // namespace

ConfidenceEvaluation EvaluateStoreConfidence(const HintStoreReader& store, StereoLayout layout,
                                             const std::string& root, const DepthProtocol& protocol,
                                             ProgressReporter* progress) {
  RequireConfidence(store);
  ConfidenceEvaluation evaluation;
  evaluation.confidence_scale = store.confidence_scale();
  evaluation.protocol = ConfidenceProtocolDescription(layout, root, protocol);
  const std::vector<std::string> errors = ErrorNames(layout);
  Collected collected;
  collected.samples.resize(errors.size());
  KittiCalibrationCache calibrations(root);
  for (size_t row = 0; row < store.size(); ++row) {
    const ImageRecord& record = store.record(row);
    if (record.status == ImageStatus::kDone) {
      try {
        Collect(store, row, layout, root, protocol, calibrations, &collected);
      } catch (const std::exception& failure) {
        evaluation.failures.push_back(ToString(record.id) + ": " + failure.what());
      }
    }
    if (progress) progress->Update(row + 1, evaluation.failures.size());
  }
  if (progress) progress->Finish(store.size(), evaluation.failures.size());
  evaluation.images_scored = collected.images;
  evaluation.gt_pixels = collected.gt_pixels;
  for (size_t e = 0; e < errors.size(); ++e) {
    evaluation.curves.push_back({errors[e], Sparsify(collected.samples[e])});
  }
  for (const int threshold : kReportedConfidenceThresholds) {
    ConfidenceThresholdRow kept;
    kept.threshold = threshold;
    int64_t count = 0;
    for (size_t e = 0; e < errors.size(); ++e) {
      double sum = 0.0;
      count = 0;
      for (const ConfidenceSample& sample : collected.samples[e]) {
        if (sample.confidence < threshold) continue;
        sum += sample.error;
        ++count;
      }
      kept.mean_error.push_back(count > 0 ? sum / static_cast<double>(count) : std::nan(""));
    }
    kept.gt_coverage = collected.gt_pixels > 0
                           ? static_cast<double>(count) / static_cast<double>(collected.gt_pixels)
                           : std::nan("");
    evaluation.kept.push_back(kept);
  }
  return evaluation;
}

std::string ConfidenceProtocolDescription(StereoLayout layout, const std::string& root,
                                          const DepthProtocol& protocol) {
  if (layout == StereoLayout::kKittiRaw) return LidarProtocolDescription(protocol);
  return fmt::format("ground-truth disparity of the {} layout under {}", NameOf(layout), root);
}

std::optional<std::vector<ConfidenceErrorCurve>> EvaluateImageConfidence(
    const HintStoreReader& store, size_t row, StereoLayout layout, const std::string& root,
    const DepthProtocol& protocol, KittiCalibrationCache& calibrations) {
  RequireConfidence(store);
  const std::vector<std::string> errors = ErrorNames(layout);
  Collected collected;
  collected.samples.resize(errors.size());
  if (!Collect(store, row, layout, root, protocol, calibrations, &collected)) return std::nullopt;
  std::vector<ConfidenceErrorCurve> curves;
  for (size_t e = 0; e < errors.size(); ++e) {
    curves.push_back({errors[e], Sparsify(std::move(collected.samples[e]))});
  }
  return curves;
}

std::string FormatConfidenceText(const ConfidenceEvaluation& evaluation) {
  std::string text = fmt::format("{}\nConfidence: {}\nImages scored: {}, ground-truth pixels {}\n",
                                 evaluation.protocol, evaluation.confidence_scale,
                                 evaluation.images_scored, evaluation.gt_pixels);
  for (const ConfidenceErrorCurve& curve : evaluation.curves) {
    text += fmt::format(
        "\nSparsification of {} ({} pixels): AUSE {} (area between the curve and the oracle), "
        "AURC {}\n  removed  {:>8}  {:>8}\n",
        curve.error, curve.curve.pixels, Figure(curve.curve.ause), Figure(curve.curve.aurc),
        "curve", "oracle");
    for (size_t i = 0; i < curve.curve.removed.size(); ++i) {
      text += fmt::format("  {:6.2f}   {:>8}  {:>8}\n", curve.curve.removed[i],
                          Figure(curve.curve.error[i]), Figure(curve.curve.oracle[i]));
    }
  }
  text += "\nKept at a minimum confidence:\n  threshold  GT coverage";
  for (const ConfidenceErrorCurve& curve : evaluation.curves)
    text += fmt::format("  {:>13}", curve.error);
  text += "\n";
  for (const ConfidenceThresholdRow& row : evaluation.kept) {
    text += fmt::format("  {:9d}  {:>11}", row.threshold, Figure(row.gt_coverage));
    for (double value : row.mean_error) text += fmt::format("  {:>13}", Figure(value));
    text += "\n";
  }
  for (const std::string& failure : evaluation.failures) text += "failed: " + failure + "\n";
  return text;
}

nlohmann::json ConfidenceJson(const ConfidenceEvaluation& evaluation) {
  const auto number = [](double value) -> nlohmann::json {
    return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
  };
  const auto numbers = [&](const std::vector<double>& values) {
    nlohmann::json list = nlohmann::json::array();
    for (double value : values) list.push_back(number(value));
    return list;
  };
  nlohmann::json json = {{"protocol", evaluation.protocol},
                         {"confidence_scale", evaluation.confidence_scale},
                         {"images", evaluation.images_scored},
                         {"gt_pixels", evaluation.gt_pixels},
                         {"failures", evaluation.failures}};
  for (const ConfidenceErrorCurve& curve : evaluation.curves) {
    json["curves"].push_back({{"error", curve.error},
                              {"pixels", curve.curve.pixels},
                              {"ause", number(curve.curve.ause)},
                              {"aurc", number(curve.curve.aurc)},
                              {"removed", curve.curve.removed},
                              {"error_curve", numbers(curve.curve.error)},
                              {"oracle", numbers(curve.curve.oracle)}});
  }
  for (const ConfidenceThresholdRow& row : evaluation.kept) {
    nlohmann::json entry = {{"threshold", row.threshold}, {"gt_coverage", number(row.gt_coverage)}};
    for (size_t e = 0; e < row.mean_error.size(); ++e) {
      entry[evaluation.curves[e].error] = number(row.mean_error[e]);
    }
    json["kept"].push_back(entry);
  }
  return json;
}

std::string FormatConfidenceCsv(const ConfidenceEvaluation& evaluation) {
  std::string csv = "kind,error,removed,curve,oracle,ause,threshold,gt_coverage,mean_error\n";
  for (const ConfidenceErrorCurve& curve : evaluation.curves) {
    for (size_t i = 0; i < curve.curve.removed.size(); ++i) {
      csv += fmt::format("curve,{},{:.4f},{},{},{},,,\n", curve.error, curve.curve.removed[i],
                         Figure(curve.curve.error[i]), Figure(curve.curve.oracle[i]),
                         Figure(curve.curve.ause));
    }
  }
  for (const ConfidenceThresholdRow& row : evaluation.kept) {
    for (size_t e = 0; e < row.mean_error.size(); ++e) {
      csv += fmt::format("kept,{},,,,,{},{},{}\n", evaluation.curves[e].error, row.threshold,
                         Figure(row.gt_coverage), Figure(row.mean_error[e]));
    }
  }
  return csv;
}

}  // namespace depth_hints
