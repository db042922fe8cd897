#include "dataset/kitti_2015_layout.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "dataset/calibration.h"
#include "dataset/manifest_lines.h"

namespace depth_hints {

namespace fs = std::filesystem;

StereoManifest Kitti2015Manifest(const std::string& root) {
  StereoManifest manifest;
  manifest.source = root;
  bool any_split = false;
  for (const char* split : {"training", "testing"}) {
    const fs::path left_folder = fs::path(root) / split / "image_2";
    std::error_code error;
    if (!fs::is_directory(left_folder, error)) continue;
    any_split = true;
    std::vector<fs::path> left_images;
    for (const auto& entry : fs::directory_iterator(left_folder, error)) {
      if (entry.path().extension() == ".png") left_images.push_back(entry.path());
    }
    std::sort(left_images.begin(), left_images.end());
    for (const fs::path& left : left_images) {
      ManifestPair pair;
      pair.sequence = fmt::format("{}/{}", split, left.stem().string());
      pair.left_path = AbsoluteNormal(left);
      pair.right_path = AbsoluteNormal(fs::path(root) / split / "image_3" / left.filename());
      // Calibration files are per scene: <split>/calib_*/<scene>.txt for <scene>_10.png.
      const std::string scene = left.stem().string().substr(0, left.stem().string().find('_'));
      try {
        pair.calibration = ReadKittiColourPairCalibration(
            (fs::path(root) / split / "calib_cam_to_cam" / (scene + ".txt")).string(),
            (fs::path(root) / split / "calib_velo_to_cam" / (scene + ".txt")).string());
      } catch (const CalibrationError& bad_calibration) {
        manifest.lines.push_back(BadScannedLine(std::move(pair), bad_calibration.what()));
        continue;
      }
      manifest.lines.push_back(ScannedLine(std::move(pair)));
    }
  }
  if (!any_split) {
    throw std::runtime_error(fmt::format(
        "{} is not a KITTI 2015 folder: it has neither training/image_2 nor testing/image_2",
        root));
  }
  manifest.sha256 = ListingSha256(manifest.lines);
  return manifest;
}

std::optional<std::string> Kitti2015DisparityTruthPath(const std::string& root, const ImageId& id) {
  if (id.side != Side::kLeft) return std::nullopt;
  const fs::path name(id.sequence);  // "training/000000_10"
  return (fs::path(root) / name.parent_path() / "disp_occ_0" / name.filename())
      .concat(".png")
      .string();
}

}  // namespace depth_hints
