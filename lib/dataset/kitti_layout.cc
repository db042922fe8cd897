#include "dataset/kitti_layout.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <limits>
#include <set>
#include <stdexcept>
#include <tuple>

#include "dataset/calibration.h"
#include "dataset/input_text.h"
#include "dataset/manifest_lines.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

const char* const kImageExtensions[] = {".png", ".jpg", ".jpeg"};

// Frame numbers of the image files in one camera's data folder.
std::set<int> FramesIn(const fs::path& data_dir) {
  std::set<int> frames;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(data_dir, error)) {
    const std::string stem = entry.path().stem().string();
    const std::string extension = entry.path().extension().string();
    const bool is_image = std::find(std::begin(kImageExtensions), std::end(kImageExtensions),
                                    extension) != std::end(kImageExtensions);
    if (!is_image || stem.empty() || stem.size() > 10 ||
        !std::all_of(stem.begin(), stem.end(), ::isdigit)) {
      continue;
    }
    int frame = 0;
    const auto [end, parsed] = std::from_chars(stem.data(), stem.data() + stem.size(), frame);
    if (parsed != std::errc() || end != stem.data() + stem.size()) {
      throw std::runtime_error(fmt::format(
          "{}: frame number {} is beyond the largest this tool handles ({}); rename or remove it",
          entry.path().string(), stem, std::numeric_limits<int>::max()));
    }
    frames.insert(frame);
  }
  return frames;
}

}  // namespace

std::string KittiImageStem(const std::string& root, const std::string& sequence, int frame,
                           Side camera) {
  return (fs::path(root) / sequence / CameraFolder(camera) / "data" / FrameFileStem(frame))
      .string();
}

template <>
const Registry<ImageExtension>& RegistryOf<ImageExtension>() {
  using Entry = NamedValue<ImageExtension>;
  static const Registry<ImageExtension> registry =
      MakeRegistry<ImageExtension>([](ImageExtension extension) {
        switch (extension) {
          case ImageExtension::kAuto:
            return Entry{extension, "auto",
                         "the one that exists (a frame with both fails, naming them: their hints "
                         "differ)"};
          case ImageExtension::kPng:
            return Entry{extension, "png", ".png files"};
          case ImageExtension::kJpg:
            return Entry{extension, "jpg", ".jpg (or .jpeg) files"};
        }
        return Entry{};
      });
  return registry;
}

std::optional<std::string> FindKittiImage(const std::string& root, const std::string& sequence,
                                          int frame, Side camera) {
  const std::string stem = KittiImageStem(root, sequence, frame, camera);
  for (const char* extension : kImageExtensions) {
    std::error_code error;
    if (fs::is_regular_file(stem + extension, error)) return stem + extension;
  }
  return std::nullopt;
}

FoundImage FindKittiImageFile(const std::string& root, const std::string& sequence, int frame,
                              Side camera, ImageExtension extension) {
  const std::string stem = KittiImageStem(root, sequence, frame, camera);
  const auto existing = [&](std::initializer_list<const char*> extensions) {
    for (const char* candidate : extensions) {
      std::error_code error;
      if (fs::is_regular_file(stem + candidate, error)) return std::optional(stem + candidate);
    }
    return std::optional<std::string>();
  };
  const std::optional<std::string> png = existing({".png"});
  const std::optional<std::string> jpg = existing({".jpg", ".jpeg"});
  // A name that is taken by something other than a file: said as such, not as missing.
  const auto taken =
      [&](std::initializer_list<const char*> extensions) -> std::optional<FoundImage> {
    for (const char* candidate : extensions) {
      const std::string path = stem + candidate;
      std::error_code error;
      if (!fs::exists(fs::symlink_status(path, error))) continue;
      const fs::file_status target = fs::status(path, error);
      const char* what = fs::is_directory(target) ? "is a folder, not an image file"
                         : !fs::exists(target)    ? "is a link to nothing"
                                                  : "is not a regular file";
      return FoundImage{std::nullopt, fmt::format("{} {}", path, what)};
    }
    return std::nullopt;
  };
  switch (extension) {
    case ImageExtension::kPng:
      if (png) return {png, {}};
      if (auto entry = taken({".png"})) return *entry;
      return {std::nullopt, fmt::format("missing image {}.png{}", stem,
                                        jpg ? fmt::format(" ({} exists: --image-ext jpg reads it)",
                                                          fs::path(*jpg).filename().string())
                                            : "")};
    case ImageExtension::kJpg:
      if (jpg) return {jpg, {}};
      if (auto entry = taken({".jpg", ".jpeg"})) return *entry;
      return {std::nullopt, fmt::format("missing image {}.jpg{}", stem,
                                        png ? " (a .png exists: --image-ext png reads it)" : "")};
    case ImageExtension::kAuto:
      break;
  }
  if (png && jpg) {
    return {std::nullopt,
            fmt::format("both {} and {} exist (their hints differ): choose one with --image-ext "
                        "png or --image-ext jpg",
                        *png, *jpg)};
  }
  if (png) return {png, {}};
  if (jpg) return {jpg, {}};
  if (auto entry = taken({".png", ".jpg", ".jpeg"})) return *entry;
  return {std::nullopt, fmt::format("missing image {}.png (nor .jpg)", stem)};
}

std::vector<ImageId> ScanKittiRaw(const std::string& root) {
  std::error_code error;
  if (!fs::is_directory(root, error)) {
    throw std::runtime_error(fmt::format("KITTI root {} is not a readable folder", root));
  }
  std::vector<ImageId> images;
  for (const auto& date : fs::directory_iterator(root, error)) {
    if (!date.is_directory()) continue;
    for (const auto& drive : fs::directory_iterator(date.path(), error)) {
      if (!drive.is_directory()) continue;
      const std::set<int> left = FramesIn(drive.path() / CameraFolder(Side::kLeft) / "data");
      const std::set<int> right = FramesIn(drive.path() / CameraFolder(Side::kRight) / "data");
      const std::string sequence =
          date.path().filename().string() + "/" + drive.path().filename().string();
      for (int frame : left) {
        if (right.count(frame) == 0) continue;
        images.push_back({sequence, frame, Side::kLeft});
        images.push_back({sequence, frame, Side::kRight});
      }
    }
  }
  std::sort(images.begin(), images.end(), [](const ImageId& a, const ImageId& b) {
    return std::make_tuple(a.sequence, a.frame, a.side) <
           std::make_tuple(b.sequence, b.frame, b.side);
  });
  return images;
}

StereoManifest KittiRawManifest(const std::string& root, const SplitList& split,
                                ImageExtension extension) {
  StereoManifest manifest;
  manifest.source = root;
  manifest.sha256 = split.sha256;
  KittiCalibrationCache calibrations(root);
  for (const SplitLine& split_line : split.lines) {
    if (!split_line.id) {
      manifest.lines.push_back(MakeLine(split_line.line_number, split_line.text, std::nullopt,
                                        fmt::format("{}: {}", split.path, split_line.error)));
      continue;
    }
    const ImageId& id = *split_line.id;
    ManifestPair pair;
    pair.sequence = id.sequence;
    pair.frame = id.frame;
    pair.only_side = id.side;
    std::string error;
    for (const Side camera : {Side::kLeft, Side::kRight}) {
      const FoundImage found = FindKittiImageFile(root, id.sequence, id.frame, camera, extension);
      const std::string stem = KittiImageStem(root, id.sequence, id.frame, camera);
      if (!found.path && error.empty()) {
        // A row of one side needs both: the other one is named as such, not as the row's image.
        error = camera == id.side
                    ? found.error
                    : fmt::format("the other view of the pair ({} camera) is needed: {}",
                                  camera == Side::kLeft ? "left" : "right", found.error);
        for (const char* suffix : {".png", ".jpg"}) {  // a link to nothing, or a loop
          std::error_code link_error;
          if (fs::is_symlink(fs::symlink_status(stem + suffix, link_error))) {
            error = UnreadableReason(camera == Side::kLeft ? "left" : "right", stem + suffix);
            break;
          }
        }
      }
      (camera == Side::kLeft ? pair.left_path : pair.right_path) =
          AbsoluteNormal(found.path ? *found.path : stem + ".png");
    }
    if (error.empty()) error = CheckImagesReadable(pair);
    if (error.empty()) {
      try {
        pair.calibration = calibrations.ColourPairOf(id.sequence);
      } catch (const CalibrationError& bad_calibration) {
        error = bad_calibration.what();
      }
    }
    if (!error.empty()) {
      error = fmt::format("{}:{}: '{}': {}", split.path, split_line.line_number,
                          ShortText(split_line.text), error);
    }
    manifest.lines.push_back(
        MakeLine(split_line.line_number, split_line.text, std::move(pair), std::move(error)));
  }
  return manifest;
}

std::string VelodyneScanPath(const std::string& kitti_root, const ImageId& id) {
  return fmt::format("{}/{}/velodyne_points/data/{}.bin", kitti_root, id.sequence,
                     FrameFileStem(id.frame));
}

}  // namespace depth_hints
