// OpenCV's speckle filter (cv::filterSpeckles) on CV_16SC1 disparities, with the same output:
// every region of at most max_region_pixels pixels becomes new_value, where a region is a
// 4-connected set of pixels other than new_value whose neighbours differ by at most
// max_difference. Regions are found as horizontal runs joined by union-find, not by flood fill.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace depth_hints {

// The memory one FilterSpeckles call needs, kept between calls (one per thread).
struct SpeckleWorkspace {
  std::vector<int32_t> run_begin, run_end;  // x range of each run, rows' runs in order
  std::vector<int32_t> row_first_run;       // each row's first run; one more entry at the end
  std::vector<int32_t> parent, pixels;      // union-find over runs; pixels of a root's region
  std::vector<uint8_t> valid, boundary;     // one row: pixels not new_value; run cannot go on
};

void FilterSpeckles(cv::Mat& disparity, int16_t new_value, int max_region_pixels,
                    int max_difference, SpeckleWorkspace* workspace);

}  // namespace depth_hints
