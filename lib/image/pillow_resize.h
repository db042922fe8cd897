// Lanczos resizing that reproduces Pillow exactly, for images that must match PIL-made data.
// Pure functions: safe from any thread.
#pragma once

#include <opencv2/core.hpp>

#include "util/cpu_features.h"

namespace depth_hints {

// Resizes a CV_8UC3 image (any channel order; channels are independent) to size (width,
// height in pixels); the result is byte-identical to Pillow 9.4's
// Image.resize(size, Image.LANCZOS). Throws std::invalid_argument if rgb is empty or not
// CV_8UC3, or size is not positive. `isa` picks the copy of the inner sum (the same bytes).
cv::Mat PillowLanczosResize(const cv::Mat& rgb, cv::Size size, KernelIsa isa = KernelIsa::kBest);

}  // namespace depth_hints
