// Readers of benchmark ground truth, each giving CV_32FC1 disparity in pixels (or depth in
// metres) with 0 where there is none: image/disparity_file.h's, whose errors they throw as
// GroundTruthError naming the file when it is missing, unreadable or not of the expected kind.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace depth_hints {

// Each is the image/disparity_file.h reader named beside it (see there for the format).
cv::Mat ReadKitti16BitPng(const std::string& path);  // ReadKitti16BitMap: KITTI 2015, depth maps
cv::Mat ReadPfm(const std::string& path);            // ReadPfmValues
cv::Mat ReadPfmDisparity(const std::string& path);   // ReadPfmDisparityMap: Middlebury disp0GT.pfm
// ReadScaledPngMap: Middlebury 2005/2006 disp1.png at reduced size (scale 3 for ThirdSize, 2
// for HalfSize, 1 for full size).
cv::Mat ReadScaledPngDisparity(const std::string& path, double scale);

}  // namespace depth_hints
