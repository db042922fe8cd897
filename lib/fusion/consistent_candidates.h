// Consistent-candidate fusion (--holes cross-check): where a view's hint fails the left-right
// cross-check, the sweep is fused again with only the candidates whose disparity there agrees with
// the other view's hint at the pixel it matches, and a winner of that pass replaces the hint.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "dataset/image_id.h"
#include "fusion/fusion.h"

namespace depth_hints {

// `candidates` of view `side`, each with a disparity only at pixels where `refuse` (CV_8UC1) is
// set and the candidate passes the cross-check against `other_disparity` with `max_pixels`
// (CrossCheckPasses); no disparity elsewhere.
std::vector<FusionCandidate> ConsistentCandidates(const std::vector<FusionCandidate>& candidates,
                                                  const cv::Mat& other_disparity,
                                                  const cv::Mat& refuse, Side side,
                                                  float max_pixels);

// Where `refused` (a fusion of ConsistentCandidates, with the confidence and reference rule of
// `fused`) has a hint, it replaces `fused`'s and `passes` is set there. Returns how many pixels.
size_t AdoptConsistentHints(const FusedHint& refused, FusedHint* fused, cv::Mat* passes);

}  // namespace depth_hints
