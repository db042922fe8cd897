// A stereo pair's two images decoded as RGB and resized to the hint resolution with the
// Pillow-exact resize; one error type, naming the file, for whatever is wrong with the files.
// Reentrant: threads may load pairs at once; a StereoPair is a plain value (one per task).
#pragma once

#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

#include "dataset/image_id.h"

namespace depth_hints {

// A problem with one image's input files; the message names the file and the problem.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StereoPair {
  cv::Mat left, right;   // 8-bit RGB at the hint resolution
  cv::Size source_size;  // size of the images on disk
};

// Decodes and Pillow-LANCZOS-resizes both images of a pair. Throws InputError for a missing,
// unreadable, corrupt or truncated file, or a size mismatch.
StereoPair LoadStereoPairFiles(const std::string& left_path, const std::string& right_path,
                               cv::Size hint_size);
// The same for a KITTI raw frame, whose images it finds (.png or .jpg).
StereoPair LoadStereoPair(const std::string& kitti_root, const ImageId& id, cv::Size hint_size);

}  // namespace depth_hints
