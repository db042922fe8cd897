// The .npy file of one hint as the reference writes it (export --format npy, hint_export.h):
// float32 (1,H,W) depth, 0 = no hint.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "util/output_file.h"

namespace depth_hints {

// Writes one float32 array of shape (1, rows, cols) as a .npy (format 1.0, byte for byte as numpy
// writes it) under the output rule. Throws StoreError (bad array) or OutputError naming the file.
void WriteNpyDepth(const std::string& path, const cv::Mat& depth, const OutputRule& rule = {});

}  // namespace depth_hints
