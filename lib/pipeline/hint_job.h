// The work of one image: load its stereo pair at the hint resolution, match the sweep, fuse.
#pragma once

#include <opencv2/core.hpp>

#include <stdexcept>
#include <string>

#include "dataset/hint_camera.h"
#include "dataset/image_id.h"
#include "fusion/fusion.h"
#include "stereo/sgbm_sweep.h"

namespace depth_hints {

// A problem with one image's input files; the message names the file and the problem.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StereoPair {
  cv::Mat left, right;    // 8-bit RGB at the hint resolution
  cv::Size source_size;   // size of the images on disk
};

// Decodes and Pillow-LANCZOS-resizes both images of a pair. Throws InputError for a missing,
// unreadable, corrupt or truncated file, or a size mismatch.
StereoPair LoadStereoPairFiles(const std::string& left_path, const std::string& right_path,
                               cv::Size hint_size);
// The same for a KITTI raw frame, whose images it finds (.png or .jpg).
StereoPair LoadStereoPair(const std::string& kitti_root, const ImageId& id, cv::Size hint_size);

// Seconds spent in each step of MakeHint.
struct HintTimings {
  double match = 0.0;
  double fuse = 0.0;
};

// The fused hint of `side` of a loaded pair, fused with `fusion` in `workspace` (one per
// thread), warping with camera.WarpInverseIntrinsics(); adds its step times to `timings` if given.
FusedHint MakeHint(const StereoPair& pair, Side side, const SweepMatcher& matcher,
                   const HintCamera& camera, const FusionOptions& fusion,
                   FusionWorkspace* workspace, HintTimings* timings = nullptr);

}  // namespace depth_hints
