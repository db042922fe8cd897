// What can be wrong inside one stored hint, whatever its index says: checks of the disparity and
// setting maps against each other and against the sweep that made them.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "stereo/sweep_config.h"

namespace depth_hints {

struct HintConsistency {
  // One phrase per kind of problem found, "<n> pixels <what>": negative disparities, a setting
  // where there is no disparity or none where there is one, a setting the sweep lacks, a
  // disparity beyond the range of its winning setting. Empty for a consistent hint.
  std::vector<std::string> problems;
  double coverage = 0;  // share of pixels with a disparity > 0
};

// `disparity` CV_16SC1 (1/16 px, 0 = no hint), `setting` CV_8UC1 of the same size. With
// `extra_candidate`, setting sweep.settings.size() is the extra candidate's (any disparity).
HintConsistency CheckHintConsistency(const cv::Mat& disparity, const cv::Mat& setting,
                                     const SweepConfig& sweep, bool extra_candidate = false);

}  // namespace depth_hints
