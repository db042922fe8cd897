// The first frame of the built-in synthetic street as an 8-bit RGB stereo pair, for the
// matcher's tests and benchmarks.
#pragma once

#include <opencv2/imgproc.hpp>
#include <utility>

#include "synthetic/synthetic_sequence.h"

namespace depth_hints::testing {

inline std::pair<cv::Mat, cv::Mat> SyntheticRgbPair(int width, int height) {
  SyntheticSequenceOptions options;
  options.num_frames = 1;
  options.width = width;
  options.height = height;
  options.supersampling = 1;
  const SyntheticFrame frame = RenderSyntheticFrame(options, 0);
  cv::Mat left, right;
  cv::cvtColor(frame.left.image, left, cv::COLOR_BGR2RGB);
  cv::cvtColor(frame.right.image, right, cv::COLOR_BGR2RGB);
  return {left, right};
}

}  // namespace depth_hints::testing
