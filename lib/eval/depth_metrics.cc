#include "eval/depth_metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "eval/disparity_metrics.h"
#include "eval/masked_pixels.h"

namespace depth_hints {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool IsPositiveDepth(double depth) { return depth > 0.0 && std::isfinite(depth); }

}  // namespace

cv::Rect GargCrop(cv::Size size) {
  const int top = static_cast<int>(0.40810811 * size.height);
  const int bottom = static_cast<int>(0.99189189 * size.height);
  const int left = static_cast<int>(0.03594771 * size.width);
  const int right = static_cast<int>(0.96405229 * size.width);
  return cv::Rect(left, top, right - left, bottom - top);
}

cv::Mat EvaluationMask(const cv::Mat& ground_truth, const DepthProtocol& protocol) {
  if (ground_truth.type() != CV_32FC1) {
    throw std::invalid_argument("EvaluationMask: the ground truth must be CV_32FC1 depth");
  }
  cv::Mat mask = (ground_truth > protocol.min_depth) & (ground_truth < protocol.max_depth);
  if (protocol.garg_crop) {
    cv::Mat crop = cv::Mat::zeros(mask.size(), CV_8UC1);
    crop(GargCrop(mask.size())).setTo(255);
    mask &= crop;
  }
  return mask;
}

DepthMetrics ComputeDepthMetrics(const cv::Mat& predicted, const cv::Mat& ground_truth,
                                 const cv::Mat& mask, const DepthProtocol& protocol) {
  if (predicted.type() != CV_32FC1 || ground_truth.type() != CV_32FC1 || mask.type() != CV_8UC1 ||
      predicted.size() != ground_truth.size() || mask.size() != predicted.size()) {
    throw std::invalid_argument(
        "ComputeDepthMetrics: predicted and ground-truth depth must be CV_32FC1 and the mask "
        "CV_8UC1, all of one size");
  }
  double abs_rel = 0.0, sq_rel = 0.0, squared = 0.0, squared_log = 0.0;
  int64_t pixels = 0, within[3] = {0, 0, 0};
  ForEachMaskedPixel(
      predicted, ground_truth, mask, [&](int x, int y, float prediction, float truth) {
        const double gt = truth;
        double pred = prediction;
        if (protocol.clamp_predictions) {
          pred = std::clamp(pred, static_cast<double>(protocol.min_depth),
                            static_cast<double>(protocol.max_depth));
        }
        if (!IsPositiveDepth(gt) || !IsPositiveDepth(pred)) {
          throw std::invalid_argument(fmt::format(
              "ComputeDepthMetrics: pixel ({}, {}) is in the mask but its ground truth {} or "
              "prediction {} is not a positive depth",
              x, y, gt, pred));
        }
        const double error = gt - pred;
        abs_rel += std::abs(error) / gt;
        sq_rel += error * error / gt;
        squared += error * error;
        const double log_error = std::log(gt) - std::log(pred);
        squared_log += log_error * log_error;
        const double ratio = std::max(gt / pred, pred / gt);
        within[0] += ratio < 1.25;
        within[1] += ratio < 1.25 * 1.25;
        within[2] += ratio < 1.25 * 1.25 * 1.25;
        ++pixels;
      });
  if (pixels == 0) return {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  const double n = static_cast<double>(pixels);
  return {abs_rel / n,
          sq_rel / n,
          std::sqrt(squared / n),
          std::sqrt(squared_log / n),
          static_cast<double>(within[0]) / n,
          static_cast<double>(within[1]) / n,
          static_cast<double>(within[2]) / n};
}

cv::Mat ConvertDepthDisparity(const cv::Mat& map, double focal_baseline) {
  CV_Assert(map.type() == CV_32FC1);
  cv::Mat converted(map.size(), CV_32FC1);
  for (int y = 0; y < map.rows; ++y) {
    const float* in = map.ptr<float>(y);
    float* out = converted.ptr<float>(y);
    for (int x = 0; x < map.cols; ++x) {
      out[x] = IsPositiveDepth(in[x]) ? static_cast<float>(focal_baseline / in[x]) : 0.f;
    }
  }
  return converted;
}

DepthScore ScoreDepth(const cv::Mat& predicted, const cv::Mat& ground_truth,
                      const DepthProtocol& protocol, double focal_baseline) {
  if (predicted.type() != CV_32FC1 || predicted.size() != ground_truth.size()) {
    throw std::invalid_argument(fmt::format(
        "ScoreDepth: the prediction must be CV_32FC1 depth at the ground truth's size {}x{} "
        "(got {}x{})",
        ground_truth.cols, ground_truth.rows, predicted.cols, predicted.rows));
  }
  const cv::Mat counted = EvaluationMask(ground_truth, protocol);
  const cv::Mat scored = counted & HasValue(predicted);
  DepthScore score;
  score.gt_pixels = cv::countNonZero(counted);
  score.scored_pixels = cv::countNonZero(scored);
  score.coverage = Coverage(score.scored_pixels, score.gt_pixels);
  score.metrics = ComputeDepthMetrics(predicted, ground_truth, scored, protocol);
  score.d1 = BadPixelShare(ConvertDepthDisparity(predicted, focal_baseline),
                           ConvertDepthDisparity(ground_truth, focal_baseline), scored,
                           BadPixelRule::KittiD1());
  return score;
}

}  // namespace depth_hints
