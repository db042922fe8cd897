// The middlebury-2014 layout (Middlebury 2014 stereo): its scenes, their calibration and where
// the ground-truth disparity of each lies.
#pragma once

#include <optional>
#include <string>

#include "dataset/image_id.h"
#include "dataset/stereo_manifest.h"

namespace depth_hints {

// Every folder under root holding im0.png and im1.png, named by its path under root;
// calibration from its calib.txt (cam0 fx, baseline in mm, doffs) when present (an unreadable
// one makes the scene bad). Throws std::runtime_error when root is not a folder or holds no such
// scene.
StereoManifest Middlebury2014Manifest(const std::string& root);

// <root>/<name>/disp0GT.pfm of a left image named "<name>"; nullopt for right images.
std::optional<std::string> Middlebury2014DisparityTruthPath(const std::string& root,
                                                            const ImageId& id);

}  // namespace depth_hints
