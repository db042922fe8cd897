// Disparity (or depth) maps in the files benchmarks and stereo networks write, each as CV_32FC1
// with 0 where there is none. Every reader bounds the size a header declares (image_io.h's limits)
// before it allocates, and throws ImageError naming the file when it is missing, unreadable or not
// of the expected kind.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace depth_hints {

// KITTI's 16-bit grey PNG maps, value / 256 with 0 = none: stereo 2012/2015 disp_occ_0 and
// disp_noc_0 (disparity in pixels), depth completion's velodyne_raw and groundtruth (metres).
cv::Mat ReadKitti16BitMap(const std::string& path);

// A one-channel PFM ("Pf"): rows stored bottom to top, byte order from the sign of the scale
// (negative = little-endian); the scale's magnitude is not applied (Middlebury's files carry
// 1/255 there, yet hold disparities in pixels; cv::imread would divide by it). Values as stored.
cv::Mat ReadPfmValues(const std::string& path);

// A PFM of disparity in pixels, infinity (any non-finite value) = none (becomes 0).
cv::Mat ReadPfmDisparityMap(const std::string& path);

// An 8-bit grey PNG of disparity = value / scale, 0 = none.
cv::Mat ReadScaledPngMap(const std::string& path, double scale);

// Disparity in pixels from a file chosen by its extension: `.png` ReadKitti16BitMap, `.npy`
// float32 (1,H,W) or (H,W) (npy_image.h), `.pfm` ReadPfmDisparityMap; values that are not positive
// and finite become 0 (none).
cv::Mat ReadDisparityFile(const std::string& path);

// The extensions ReadDisparityFile reads, in the order they are looked for.
inline constexpr const char* kDisparityFileExtensions[] = {".png", ".npy", ".pfm"};

}  // namespace depth_hints
