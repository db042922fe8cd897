#include "dataset/stereo_manifest.h"

#include <stdexcept>

#include "dataset/kitti_2015_layout.h"
#include "dataset/middlebury_2014_layout.h"

namespace depth_hints {

template <>
const Registry<StereoLayout>& RegistryOf<StereoLayout>() {
  using Entry = NamedValue<StereoLayout>;
  static const Registry<StereoLayout> registry =
      MakeRegistry<StereoLayout>([](StereoLayout layout) {
        switch (layout) {
          case StereoLayout::kKittiRaw:
            return Entry{layout, "kitti-raw",
                         "KITTI raw: <root>/<date>/<drive>/image_02|03/data/<frame>.png|jpg, "
                         "images from --split"};
          case StereoLayout::kKitti2015:
            return Entry{layout, "kitti-2015",
                         "KITTI 2015 stereo: <root>/training|testing/image_2|image_3/<name>.png"};
          case StereoLayout::kMiddlebury2014:
            return Entry{layout, "middlebury-2014",
                         "Middlebury 2014: every <root>/.../<scene>/ with im0.png, im1.png "
                         "(calib.txt)"};
        }
        return Entry{};
      });
  return registry;
}

namespace {
constexpr std::string_view kLayoutListingSeparator = " layout of ";
}  // namespace

std::string LayoutListing(StereoLayout layout, const std::string& root) {
  return std::string(NameOf(layout)) + std::string(kLayoutListingSeparator) + root;
}

std::optional<StereoLayout> LayoutOfListing(const std::string& listing) {
  const size_t separator = listing.find(kLayoutListingSeparator);
  if (separator == std::string::npos) return std::nullopt;
  return ValueNamed<StereoLayout>(std::string_view(listing).substr(0, separator));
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
