// generate --extra-candidates DIR: one more candidate per image, read from a disparity map that
// another method made (a stereo network, ground truth), fused with the sweep's by the same loss.
// The map of an image is DIR/<sequence>/image_02|image_03/<frame:010d>.png|.npy|.pfm (the layout
// `export` writes): the disparity of the base view (for a right image its own, positive and not
// mirrored), at any size; its values are scaled by hint width / its width and it is resized to
// the hint size with nearest neighbour, as stored hints are resized.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "dataset/image_id.h"

namespace depth_hints {

// The one map of `id` under `dir`. Throws InputError naming the file looked for when there is
// none, or the two found when there are more than one.
std::string ExtraCandidatePath(const std::string& dir, const ImageId& id);

// The map at `path` as raw disparity (CV_16SC1, 1/16 px at hint_size; 0 = none). Throws
// InputError naming the file when it cannot be read (disparity_file.h) or holds a disparity of
// 2048 px or more at the hint size.
cv::Mat ExtraCandidateDisparity(const std::string& path, cv::Size hint_size);

}  // namespace depth_hints
