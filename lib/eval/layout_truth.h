// What a stereo layout's ground truth is and how hints are scored against it, in one descriptor
// per layout: a new layout is one arm of LayoutTruthOf's switch. Constants: safe from any thread.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "dataset/stereo_manifest.h"
#include "eval/disparity_metrics.h"

namespace depth_hints {

struct LayoutTruth {
  const char* description;  // one line for the protocol: which file, which images
  BadPixelRule rule;        // the layout's bad-pixel rule
  // The ground-truth disparity (pixels, 0 = none) in `path`; throws GroundTruthError.
  cv::Mat (*read)(const std::string& path);
};

// The descriptor of a layout with disparity ground truth; throws std::invalid_argument for
// kitti-raw (scored against LiDAR depth: eval/depth_evaluation.h).
const LayoutTruth& LayoutTruthOf(StereoLayout layout);

}  // namespace depth_hints
