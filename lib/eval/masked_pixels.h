// Visiting the pixels that a mask selects in a predicted map and its ground truth.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

namespace depth_hints {

// Calls visit(x, y, predicted, truth) row by row for every pixel where the CV_8UC1 mask is
// non-zero. predicted and truth are CV_32FC1 of the mask's size (the caller checks).
template <typename Visit>
void ForEachMaskedPixel(const cv::Mat& predicted, const cv::Mat& truth, const cv::Mat& mask,
                        Visit visit) {
  for (int y = 0; y < mask.rows; ++y) {
    const float* prediction_row = predicted.ptr<float>(y);
    const float* truth_row = truth.ptr<float>(y);
    const uint8_t* inside = mask.ptr<uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (inside[x]) visit(x, y, prediction_row[x], truth_row[x]);
    }
  }
}

}  // namespace depth_hints
