// Readers of benchmark ground truth, each giving CV_32FC1 disparity in pixels (or depth in
// metres) with 0 where there is none: image/disparity_file.h's, whose errors they throw as
// GroundTruthError naming the file when it is missing, unreadable or not of the expected kind.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace depth_hints {

// KITTI's 16-bit grey PNG maps, value / 256 with 0 = none: stereo 2012/2015 disp_occ_0 and
// disp_noc_0 (disparity in pixels), depth completion's velodyne_raw and groundtruth (metres).
cv::Mat ReadKitti16BitPng(const std::string& path);

// A one-channel PFM ("Pf"): rows stored bottom to top, byte order from the sign of the scale
// (negative = little-endian); the scale's magnitude is not applied (Middlebury's files carry
// 1/255 there, yet hold disparities in pixels; cv::imread would divide by it). Values as stored.
cv::Mat ReadPfm(const std::string& path);

// Middlebury 2014 disp0GT.pfm: disparity in pixels, infinity = none (becomes 0).
cv::Mat ReadPfmDisparity(const std::string& path);

// Middlebury 2005/2006 disp1.png at reduced size: 8-bit grey, disparity = value / scale, 0 = none
// (scale 3 for ThirdSize, 2 for HalfSize, 1 for full size).
cv::Mat ReadScaledPngDisparity(const std::string& path, double scale);

}  // namespace depth_hints
