#include "pipeline/inspection_curves.h"

#include <fmt/format.h>

#include <memory>

#include "dataset/calibration.h"
#include "dataset/stereo_manifest.h"
#include "eval/confidence_evaluation.h"

namespace depth_hints {
namespace {

const cv::Scalar kCurveColour(180, 119, 31);   // blue
const cv::Scalar kOracleColour(14, 127, 255);  // orange

LineChart CurveChart(const ConfidenceErrorCurve& curve) {
  LineChart chart;
  chart.title = fmt::format("Sparsification of {}: AUSE {:.4f} over {} pixels", curve.error,
                            curve.curve.ause, curve.curve.pixels);
  chart.x_label = "pixels removed";
  chart.x_unit = "%";
  chart.x_scale = 100.0;
  chart.y_label = "mean " + curve.error + " of the kept pixels";
  chart.series = {
      {"least confident removed first", curve.curve.removed, curve.curve.error, kCurveColour},
      {"oracle: largest errors first", curve.curve.removed, curve.curve.oracle, kOracleColour}};
  return chart;
}

}  // namespace

ConfidenceCurvesOf GroundTruthConfidenceCurves(const HintStoreReader& store,
                                               const std::string& root) {
  const StereoLayout layout = LayoutOfListing(store.split_path()).value_or(StereoLayout::kKittiRaw);
  const DepthProtocol protocol;
  auto calibrations = std::make_shared<KittiCalibrationCache>(root);
  const std::string against = ConfidenceProtocolDescription(layout, root, protocol);
  return [&store, layout, root, protocol, calibrations, against](size_t row) {
    ConfidenceCurves result;
    try {
      const auto curves =
          EvaluateImageConfidence(store, row, layout, root, protocol, *calibrations);
      if (!curves) {
        result.summary =
            fmt::format("no sparsification curves: this image has no ground truth ({})", against);
        return result;
      }
      std::vector<std::string> figures;
      for (const ConfidenceErrorCurve& curve : *curves) {
        if (curve.curve.pixels == 0) continue;
        figures.push_back(fmt::format("{} AUSE {:.4f}", curve.error, curve.curve.ause));
        result.charts.push_back(CurveChart(curve));
      }
      result.summary =
          figures.empty()
              ? fmt::format(
                    "no sparsification curves: no pixel has both a hint and ground "
                    "truth ({})",
                    against)
              : fmt::format("{} over {} pixels with a hint and ground truth ({})",
                            fmt::join(figures, ", "), curves->front().curve.pixels, against);
    } catch (const std::exception& error) {
      result.charts.clear();
      result.summary = fmt::format("no sparsification curves: {}", error.what());
    }
    return result;
  };
}

}  // namespace depth_hints
