#include "eval/disparity_metrics.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "eval/masked_pixels.h"

namespace depth_hints {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool IsValue(float value) { return value > 0.f && std::isfinite(value); }

void CheckSameFloatMaps(const cv::Mat& predicted, const cv::Mat& ground_truth, const char* what) {
  if (predicted.type() != CV_32FC1 || ground_truth.type() != CV_32FC1 ||
      predicted.size() != ground_truth.size()) {
    throw std::invalid_argument(fmt::format(
        "{}: the predicted and ground-truth maps must both be CV_32FC1 of one size (got {}x{} "
        "type {} and {}x{} type {})",
        what, predicted.cols, predicted.rows, predicted.type(), ground_truth.cols,
        ground_truth.rows, ground_truth.type()));
  }
}

}  // namespace

std::string BadPixelRule::Name() const {
  if (relative == 0.f) return fmt::format("bad-{:.1f}", pixels);
  if (pixels == 3.f && relative == 0.05f) return "D1";
  return fmt::format("bad-{:g}px-{:g}%", pixels, 100.0 * relative);
}

double Coverage(int64_t scored_pixels, int64_t gt_pixels) {
  return gt_pixels == 0 ? kNaN
                        : static_cast<double>(scored_pixels) / static_cast<double>(gt_pixels);
}

cv::Mat HasValue(const cv::Mat& map) {
  CV_Assert(map.type() == CV_32FC1);
  cv::Mat mask(map.size(), CV_8UC1);
  for (int y = 0; y < map.rows; ++y) {
    const float* in = map.ptr<float>(y);
    uint8_t* out = mask.ptr<uint8_t>(y);
    for (int x = 0; x < map.cols; ++x) out[x] = IsValue(in[x]) ? 255 : 0;
  }
  return mask;
}

double BadPixelShare(const cv::Mat& predicted, const cv::Mat& ground_truth, const cv::Mat& mask,
                     const BadPixelRule& rule) {
  CheckSameFloatMaps(predicted, ground_truth, "BadPixelShare");
  CV_Assert(mask.type() == CV_8UC1 && mask.size() == predicted.size());
  int64_t pixels = 0, bad = 0;
  ForEachMaskedPixel(predicted, ground_truth, mask, [&](int, int, float prediction, float truth) {
    ++pixels;
    const double error = std::abs(static_cast<double>(prediction) - truth);
    if (error > rule.pixels && error > rule.relative * static_cast<double>(truth)) ++bad;
  });
  return pixels == 0 ? kNaN : static_cast<double>(bad) / static_cast<double>(pixels);
}

DisparityScore ScoreDisparity(const cv::Mat& predicted, const cv::Mat& ground_truth,
                              const BadPixelRule& rule) {
  CheckSameFloatMaps(predicted, ground_truth, "ScoreDisparity");
  const cv::Mat has_truth = HasValue(ground_truth);
  const cv::Mat both = has_truth & HasValue(predicted);
  DisparityScore score;
  score.gt_pixels = cv::countNonZero(has_truth);
  score.scored_pixels = cv::countNonZero(both);
  score.coverage = Coverage(score.scored_pixels, score.gt_pixels);
  double error_sum = 0.0;
  ForEachMaskedPixel(predicted, ground_truth, both, [&](int, int, float prediction, float truth) {
    error_sum += std::abs(static_cast<double>(prediction) - truth);
  });
  score.epe =
      score.scored_pixels == 0 ? kNaN : error_sum / static_cast<double>(score.scored_pixels);
  score.bad = BadPixelShare(predicted, ground_truth, both, rule);
  return score;
}

}  // namespace depth_hints
