// One hint as a KITTI disparity PNG (export --format png16, hint_export.h): uint16 = disparity in
// pixels of the hint's size x 256, 0 = no hint, with a JSON beside it that turns it into depth.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "store/hint_store.h"
#include "util/output_file.h"

namespace depth_hints {

// The KITTI scale: a PNG value is disparity x kPng16DisparityScale.
inline constexpr int kPng16DisparityScale = 256;

// CV_16UC1 of round(disparity x 256) where disparity (CV_32FC1, pixels, 0 = no hint) is > 0, 0
// elsewhere. Throws StoreError naming `path` when a disparity is 256 px or more (no uint16 holds
// it).
cv::Mat KittiDisparityImage(const std::string& path, const cv::Mat& disparity);

// Writes `disparity` (as KittiDisparityImage) as a 16-bit gray PNG exactly as cv::imwrite writes
// it, under the output rule. Throws StoreError or OutputError naming the file.
void WriteKittiDisparityPng(const std::string& path, const cv::Mat& disparity,
                            const OutputRule& rule);

// The JSON written beside a row's PNG: its size and scale, the store's camera at the hint size
// (fx in pixels, baseline in the store's units), how depth follows, and the row's calibration
// (metres) when it has one.
std::string Png16Description(const StoreAttributes& attributes, const ImageRecord& record);

}  // namespace depth_hints
