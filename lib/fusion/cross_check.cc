#include "fusion/cross_check.h"

#include <cmath>
#include <stdexcept>

namespace depth_hints {

cv::Mat CrossCheckPasses(const cv::Mat& disparity, const cv::Mat& other_disparity, Side side,
                         float max_pixels) {
  if (disparity.type() != CV_16SC1 || other_disparity.type() != CV_16SC1 ||
      disparity.size() != other_disparity.size()) {
    throw std::invalid_argument("the cross-check needs two CV_16SC1 hints of one size");
  }
  const int width = disparity.cols;
  const float tolerance = max_pixels * 16.0f;  // in raw units
  const float direction = side == Side::kLeft ? -1.0f : 1.0f;
  cv::Mat passes(disparity.size(), CV_8UC1);
  for (int y = 0; y < disparity.rows; ++y) {
    const int16_t* own = disparity.ptr<int16_t>(y);
    const int16_t* other = other_disparity.ptr<int16_t>(y);
    uint8_t* pass = passes.ptr<uint8_t>(y);
    for (int x = 0; x < width; ++x) {
      pass[x] = 0;
      if (own[x] <= 0) continue;
      const int matched = static_cast<int>(std::floor(x + direction * own[x] / 16.0f + 0.5f));
      if (matched < 0 || matched >= width || other[matched] <= 0) continue;
      pass[x] = std::abs(static_cast<float>(own[x] - other[matched])) <= tolerance;
    }
  }
  return passes;
}

uint8_t CrossCheckConfidence(uint8_t base, bool passes) {
  if (base == 0) return 0;
  // Half of the scale each: (base - 1) / 254 in [0, 1], plus 1 where the check passes, over 2.
  const int scaled = (base - 1) + (passes ? 254 : 0);  // 254 * 2 * score
  return static_cast<uint8_t>(1 + (scaled + 1) / 2);
}

std::string CrossCheckScale(const std::string& base_scale) {
  return "cross-check: 1 + round(127 (s + p)) with p = 1 where the hint agrees with the other "
         "view's (--cross-check), else 0, and s = (c - 1) / 254 of the fusion's confidence c: " +
         base_scale;
}

FusedHint SelectCheckedHint(FusedHint fused, const cv::Mat& passes, HoleRule rule,
                            uint8_t min_confidence, bool keep_confidence) {
  if (fused.confidence.empty() || fused.reference_keeps.empty()) {
    throw std::invalid_argument("the cross-check needs the fusion's confidence and reference rule");
  }
  const bool checked = !passes.empty();
  size_t kept = 0;
  for (int y = 0; y < fused.disparity.rows; ++y) {
    int16_t* disparity = fused.disparity.ptr<int16_t>(y);
    uint8_t* setting = fused.setting.ptr<uint8_t>(y);
    uint8_t* confidence = fused.confidence.ptr<uint8_t>(y);
    const uint8_t* reference = fused.reference_keeps.ptr<uint8_t>(y);
    const uint8_t* pass = checked ? passes.ptr<uint8_t>(y) : nullptr;
    for (int x = 0; x < fused.disparity.cols; ++x) {
      if (disparity[x] <= 0) {
        disparity[x] = 0;
        continue;
      }
      const bool agrees = checked ? pass[x] != 0 : true;
      const uint8_t base = confidence[x];
      if (checked) confidence[x] = CrossCheckConfidence(base, agrees);
      bool keep = agrees;
      switch (rule) {
        case HoleRule::kReference:
          keep = agrees && reference[x];
          break;
        case HoleRule::kNeverWin:
          break;
        case HoleRule::kConfidence:
          keep = agrees && base >= min_confidence;
          break;
        case HoleRule::kCrossCheck:
          keep = checked ? confidence[x] >= min_confidence : reference[x] != 0;
          break;
      }
      if (keep) {
        ++kept;
        continue;
      }
      disparity[x] = 0;
      setting[x] = kHoleSetting;
      confidence[x] = 0;
    }
  }
  fused.coverage = static_cast<double>(kept) / static_cast<double>(fused.disparity.total());
  fused.reference_keeps.release();
  if (!keep_confidence) fused.confidence.release();
  return fused;
}

}  // namespace depth_hints
