// The kitti-2015 layout (KITTI 2015 stereo): its pairs, their calibration and where the
// ground-truth disparity of each lies.
#pragma once

#include <optional>
#include <string>

#include "dataset/image_id.h"
#include "dataset/stereo_manifest.h"

namespace depth_hints {

// <root>/{training,testing}/image_2/<name>.png with image_3/<name>.png, named
// "<training|testing>/<name>"; calibration from <split>/calib_cam_to_cam/<scene>.txt (and
// calib_velo_to_cam/) for <scene>_NN.png, when both are present (a file that is present but
// unreadable makes the pair bad). Throws std::runtime_error when root has neither image_2 folder.
StereoManifest Kitti2015Manifest(const std::string& root);

// <root>/<split>/disp_occ_0/<name>.png (16-bit, value / 256) of a left image named
// "<split>/<name>"; nullopt for right images (the benchmark has no right ground truth).
std::optional<std::string> Kitti2015DisparityTruthPath(const std::string& root, const ImageId& id);

}  // namespace depth_hints
