#include "dataset/stereo_manifest.h"

#include <stdexcept>

#include "dataset/kitti_2015_layout.h"
#include "dataset/middlebury_2014_layout.h"

namespace depth_hints {

const std::vector<StereoLayoutInfo>& StereoLayouts() {
  static const std::vector<StereoLayoutInfo> layouts = {
      {StereoLayout::kKittiRaw, "kitti-raw",
       "KITTI raw: <root>/<date>/<drive>/image_02|03/data/<frame>.png|jpg, images from --split"},
      {StereoLayout::kKitti2015, "kitti-2015",
       "KITTI 2015 stereo: <root>/training|testing/image_2|image_3/<name>.png"},
      {StereoLayout::kMiddlebury2014, "middlebury-2014",
       "Middlebury 2014: every <root>/.../<scene>/ with im0.png, im1.png (calib.txt)"}};
  return layouts;
}

std::optional<StereoLayout> FindStereoLayout(std::string_view name) {
  for (const StereoLayoutInfo& info : StereoLayouts()) {
    if (name == info.name) return info.layout;
  }
  return std::nullopt;
}

const char* StereoLayoutName(StereoLayout layout) {
  for (const StereoLayoutInfo& info : StereoLayouts()) {
    if (info.layout == layout) return info.name;
  }
  return "?";
}

namespace {
constexpr std::string_view kLayoutListingSeparator = " layout of ";
}  // namespace

std::string LayoutListing(StereoLayout layout, const std::string& root) {
  return std::string(StereoLayoutName(layout)) + std::string(kLayoutListingSeparator) + root;
}

std::optional<StereoLayout> LayoutOfListing(const std::string& listing) {
  const size_t separator = listing.find(kLayoutListingSeparator);
  if (separator == std::string::npos) return std::nullopt;
  return FindStereoLayout(std::string_view(listing).substr(0, separator));
}

StereoManifest ScanStereoLayout(StereoLayout layout, const std::string& root) {
  switch (layout) {
    case StereoLayout::kKitti2015:
      return Kitti2015Manifest(root);
    case StereoLayout::kMiddlebury2014:
      return Middlebury2014Manifest(root);
    case StereoLayout::kKittiRaw:
      break;
  }
  throw std::invalid_argument("the kitti-raw layout is read from a split list, not scanned");
}

std::optional<std::string> DisparityTruthPath(StereoLayout layout, const std::string& root,
                                              const ImageId& id) {
  switch (layout) {
    case StereoLayout::kKitti2015:
      return Kitti2015DisparityTruthPath(root, id);
    case StereoLayout::kMiddlebury2014:
      return Middlebury2014DisparityTruthPath(root, id);
    case StereoLayout::kKittiRaw:
      break;
  }
  return std::nullopt;
}

}  // namespace depth_hints
