#include "report/base_image.h"

#include <fmt/format.h>

#include <filesystem>

#include "dataset/csv_manifest.h"
#include "dataset/kitti_layout.h"
#include "dataset/stereo_manifest.h"

namespace depth_hints {

namespace fs = std::filesystem;

BaseImageFinder::BaseImageFinder(const HintStoreReader& store, std::string root)
    : store_(store), root_(root.empty() ? store.source_root() : std::move(root)) {}

BaseImage BaseImageFinder::Find(size_t row) {
  const ImageRecord& record = store_.record(row);
  if (!record.image_path.empty()) {
    const std::string path = (fs::path(root_) / record.image_path).lexically_normal().string();
    std::error_code error;
    if (fs::is_regular_file(path, error)) return {path, {}};
    return {std::nullopt,
            fmt::format("input image {} not found (the file the hint was made from)", path)};
  }
  if (const std::optional<std::string> kitti =
          FindKittiImage(root_, record.id.sequence, record.id.frame, record.id.side)) {
    return {kitti, {}};
  }
  return FromLayoutOrManifest(record);
}

BaseImage BaseImageFinder::FromLayoutOrManifest(const ImageRecord& record) {
  if (!scanned_) {
    scanned_ = true;
    const std::string& listing = store_.split_path();
    try {
      StereoManifest manifest;
      const std::optional<StereoLayout> layout = LayoutOfListing(listing);
      if (layout && *layout != StereoLayout::kKittiRaw) {
        manifest = ScanStereoLayout(*layout, root_);
      } else if (!layout && fs::path(listing).extension() == ".csv") {
        manifest = ReadStereoManifest(listing);
      }
      for (const ManifestLine& line : manifest.lines) {
        if (line.pair) pairs_[line.pair->sequence] = {line.pair->left_path, line.pair->right_path};
      }
    } catch (const std::exception& error) {
      scan_error_ = error.what();
    }
  }
  const auto pair = pairs_.find(record.id.sequence);
  if (pair != pairs_.end()) {
    return {record.id.side == Side::kLeft ? pair->second.first : pair->second.second, {}};
  }
  if (!scan_error_.empty()) return {std::nullopt, scan_error_};
  return {std::nullopt,
          fmt::format("input image of {} not found under {} (neither a KITTI raw frame nor a "
                      "pair of the store's layout or manifest {})",
                      ToString(record.id), root_, store_.split_path())};
}

}  // namespace depth_hints
