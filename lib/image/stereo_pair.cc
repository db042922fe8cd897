#include "image/stereo_pair.h"

#include <fmt/format.h>

#include "dataset/kitti_layout.h"
#include "image/image_io.h"
#include "image/pillow_resize.h"

namespace depth_hints {
namespace {

// The path of the image of `camera`; throws InputError when there is none.
std::string FindCamera(const std::string& kitti_root, const ImageId& id, Side camera) {
  const std::optional<std::string> path = FindKittiImage(kitti_root, id.sequence, id.frame, camera);
  if (!path) {
    throw InputError(fmt::format("missing image {}.png (nor .jpg)",
                                 KittiImageStem(kitti_root, id.sequence, id.frame, camera)));
  }
  return *path;
}

cv::Mat ReadImage(const std::string& path) {
  try {
    return ReadRgbImage(path);
  } catch (const ImageError& error) {
    throw InputError(error.what());
  }
}

}  // namespace

StereoPair LoadStereoPairFiles(const std::string& left_path, const std::string& right_path,
                               cv::Size hint_size) {
  StereoPair pair;
  const cv::Mat left = ReadImage(left_path);
  const cv::Mat right = ReadImage(right_path);
  if (left.size() != right.size()) {
    throw InputError(fmt::format("left and right images differ in size ({}x{} vs {}x{}): {} / {}",
                                 left.cols, left.rows, right.cols, right.rows, left_path,
                                 right_path));
  }
  pair.source_size = left.size();
  pair.left = PillowLanczosResize(left, hint_size);
  pair.right = PillowLanczosResize(right, hint_size);
  return pair;
}

StereoPair LoadStereoPair(const std::string& kitti_root, const ImageId& id, cv::Size hint_size) {
  return LoadStereoPairFiles(FindCamera(kitti_root, id, Side::kLeft),
                             FindCamera(kitti_root, id, Side::kRight), hint_size);
}

}  // namespace depth_hints
