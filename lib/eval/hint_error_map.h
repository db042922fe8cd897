// A stored hint's error against its image's ground truth, per pixel of the hint, for pictures:
// abs rel against the projected LiDAR of a KITTI raw frame, |d - d_truth| in pixels against the
// disparity of the kitti-2015 and middlebury-2014 layouts.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "dataset/stereo_manifest.h"
#include "store/hint_store_reader.h"

namespace depth_hints {

struct HintErrorMap {
  std::string caption;  // what is compared with what
  std::string units;    // of the error
  float top = 1.f;      // an error to put at the top of a colour bar
  // CV_32FC1 at the hint size: NaN where the truth has no point, -1 where it has one but the hint
  // has no value, else the error (the largest of the truth's points that fall in the pixel).
  cv::Mat error;
};

// Of the done `row` of `store`, whose images are under `root` in `layout`; nullopt when the
// image has no ground truth. Throws GroundTruthError (or CalibrationError) for a truth that
// exists but cannot be read or does not fit the image, StoreError as the reader does.
std::optional<HintErrorMap> HintErrorAgainstTruth(const HintStoreReader& store, size_t row,
                                                  StereoLayout layout, const std::string& root);

}  // namespace depth_hints
