// The kitti-raw layout: a KITTI raw tree <root>/<date>/<date>_drive_XXXX_sync/image_0X/data/
// <frame:010d>.png (or .jpg, as many users convert them), its pairs for a split list, their
// calibration (<root>/<date>/calib_*.txt) and where each frame's Velodyne ground truth lies.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dataset/image_id.h"
#include "dataset/split_list.h"
#include "dataset/stereo_manifest.h"
#include "util/closed_set.h"

namespace depth_hints {

// The image of `camera` for a frame, without the extension.
std::string KittiImageStem(const std::string& root, const std::string& sequence, int frame,
                           Side camera);

// Which image files of a frame are read: .png, .jpg (or .jpeg), or the one that exists.
enum class ImageExtension { kAuto, kPng, kJpg };
// The registry (util/closed_set.h): "auto", "png", "jpg" as given to --image-ext, each with a line
// for --help.
template <>
const Registry<ImageExtension>& RegistryOf<ImageExtension>();

// The existing file for the frame: .png first, then .jpg, .jpeg; nullopt if none exists.
std::optional<std::string> FindKittiImage(const std::string& root, const std::string& sequence,
                                          int frame, Side camera);

// The file of the frame with the chosen extension, or why there is none: missing, its name taken by
// a folder or a broken link, or (kAuto) both a .png and a .jpg exist and the choice is the user's.
struct FoundImage {
  std::optional<std::string> path;
  std::string error;  // set when path is not
};
FoundImage FindKittiImageFile(const std::string& root, const std::string& sequence, int frame,
                              Side camera, ImageExtension extension);

// Every frame of the tree that has both a left and a right image, both sides, sorted by
// sequence and frame. Throws std::runtime_error when `root` is not a readable folder or an image
// file's frame number does not fit an int (naming the file).
std::vector<ImageId> ScanKittiRaw(const std::string& root);

// One line per split line, the pair of its frame, only_side its side; calibration from
// <root>/<date>/calib_*.txt when both files are present (a file that is present but unreadable
// makes the lines it calibrates bad); the images of `extension` (see FindKittiImageFile: a frame
// with no such file, or with both kinds under kAuto, makes its line bad).
StereoManifest KittiRawManifest(const std::string& root, const SplitList& split,
                                ImageExtension extension = ImageExtension::kAuto);

// <root>/<sequence>/velodyne_points/data/<frame:010d>.bin
std::string VelodyneScanPath(const std::string& kitti_root, const ImageId& id);

}  // namespace depth_hints
