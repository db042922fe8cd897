// File layout of a KITTI raw tree: <root>/<date>/<date>_drive_XXXX_sync/image_0X/data/
// <frame:010d>.png (or .jpg, as many users convert them).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dataset/image_id.h"

namespace depth_hints {

// The image of `camera` for a frame, without the extension.
std::string KittiImageStem(const std::string& root, const std::string& sequence, int frame,
                           Side camera);

// The existing file for the frame: .png first, then .jpg, .jpeg; nullopt if none exists.
std::optional<std::string> FindKittiImage(const std::string& root, const std::string& sequence,
                                          int frame, Side camera);

// Every frame of the tree that has both a left and a right image, both sides, sorted by
// sequence and frame. Throws std::runtime_error when `root` is not a readable folder or an image
// file's frame number does not fit an int (naming the file).
std::vector<ImageId> ScanKittiRaw(const std::string& root);

}  // namespace depth_hints
