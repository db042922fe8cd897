// A float32 2-D image from a .npy file, its declared shape bounded before anything is allocated.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace depth_hints {

// A float32 C-order .npy of shape (1, H, W) or (H, W) as CV_32FC1 H x W. The shape its header
// declares must be within the image limits (image_io.h) and match the bytes the file holds before
// the array is read. Throws ImageError naming the file and `what` it should be ("reference hint")
// when it is missing, truncated, or of another type or shape.
cv::Mat ReadFloatNpyImage(const std::string& path, const std::string& what);

}  // namespace depth_hints
