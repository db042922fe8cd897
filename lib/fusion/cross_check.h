// The left-right cross-check of a frame's two fused hints: a hint passes where the other view's
// hint at the matched pixel has a disparity within a tolerance of its own; the check feeds the
// cross-check confidence and the hole rules' choice of which never-win hints to keep.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "dataset/image_id.h"
#include "fusion/fusion.h"

namespace depth_hints {

// --cross-check's tolerance (px) for --holes cross-check when none is given, and that mode's
// threshold on the cross-check confidence; both chosen on the synthetic sample
// (docs/hint-modes.md).
constexpr float kDefaultCrossCheckPixels = 2.0f;
constexpr int kDefaultCrossCheckMinConfidence = 42;

// CV_8UC1: 1 where `disparity` (raw 1/16 px, CV_16SC1, <= 0 = no hint) of view `side` has a
// hint, the matched pixel of the other view (x - d for a left view, x + d for a right one,
// rounded) is inside the image and `other_disparity` there is a hint within `max_pixels` of it.
cv::Mat CrossCheckPasses(const cv::Mat& disparity, const cv::Mat& other_disparity, Side side,
                         float max_pixels);

// The cross-check confidence of a hint of confidence `base` (1..255, the fusion's signal):
// passing hints all above failing ones, each in the order of `base` (1..128 failing, 128..255
// passing). 0 stays 0.
uint8_t CrossCheckConfidence(uint8_t base, bool passes);
// One line: what a cross-check confidence value means over `base_scale` (ConfidenceScale).
std::string CrossCheckScale(const std::string& base_scale);

// The hint a hole rule keeps of a never-win fusion `fused` (made with keep_confidence and
// keep_reference_rule), with the check's `passes` of the frame's other view, or without it
// (empty: that view is not in the job) as the rule keeps hints unchecked. `min_confidence` is the
// threshold of kConfidence (on the fusion's confidence) and of kCrossCheck (on the cross-check
// confidence). kCrossCheck without the other view keeps the reference rule's hints. The kept
// hint's confidence is the cross-check confidence where checked, the fusion's elsewhere; it is
// released unless `keep_confidence`.
FusedHint SelectCheckedHint(FusedHint fused, const cv::Mat& passes, HoleRule rule,
                            uint8_t min_confidence, bool keep_confidence);

}  // namespace depth_hints
