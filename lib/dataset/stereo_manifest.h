// Stereo manifests: the rectified stereo pairs a job makes hints for, from a CSV file
// (csv_manifest.h) or a ready layout (kitti-raw: kitti_layout.h, kitti-2015, middlebury-2014),
// and the names of the layouts. Failures in lib/dataset: a bad line of a split list or manifest
// is kept with its error (SplitLine, ManifestLine); an input that cannot be used at all throws
// std::runtime_error naming the file (CalibrationError for calibration files), and invalid
// arguments std::invalid_argument.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dataset/image_id.h"
#include "dataset/stereo_calibration.h"
#include "util/closed_set.h"

namespace depth_hints {

struct ManifestPair {
  // The pair's name in a store: the CSV id or the layout's name (frame 0), or for kitti-raw the
  // split line's sequence and frame.
  std::string sequence;
  int frame = 0;
  std::optional<Side> only_side;  // kitti-raw: the side its split line asks for; else unset
  std::string left_path;          // absolute, lexically normal
  std::string right_path;
  std::optional<StereoCalibration> calibration;
};

struct ManifestLine {
  int line_number = 0;  // 1-based line of the manifest or split list; 0 if scanned
  std::string text;     // the line as written (as EscapeText shows it); a scanned pair's name
  // The pair the line names; unset when a bad line names none (unparsable, a repeated id).
  std::optional<ManifestPair> pair;
  std::string error;  // why the line is bad: names the manifest (or file), line and problem

  bool good() const { return error.empty(); }
};

struct StereoManifest {
  std::string source;  // the manifest file, or the layout's root
  std::string sha256;  // hex SHA-256 of the manifest (split list) bytes, or of the scanned listing
  std::vector<ManifestLine> lines;  // in file (scan) order
};

enum class StereoLayout { kKittiRaw, kKitti2015, kMiddlebury2014 };

// The registry (util/closed_set.h): each layout's name as given to --layout ("kitti-raw",
// "kitti-2015", "middlebury-2014") and one line for --help.
template <>
const Registry<StereoLayout>& RegistryOf<StereoLayout>();
// "<layout> layout of <root>": what a store made from a scanned layout records as its listing;
// LayoutOfListing reads the layout back (nullopt for any other text).
std::string LayoutListing(StereoLayout layout, const std::string& root);
std::optional<StereoLayout> LayoutOfListing(const std::string& listing);

// The pairs of a scanned layout (kitti-2015 or middlebury-2014) under root, as
// Kitti2015Manifest or Middlebury2014Manifest; kitti-raw is not scanned (its pairs come from a
// split list: KittiRawManifest) and throws std::invalid_argument.
StereoManifest ScanStereoLayout(StereoLayout layout, const std::string& root);

// Where the layout keeps the ground-truth disparity of an image; nullopt when it has none for it
// (kitti-raw, whose ground truth is a Velodyne scan: VelodyneScanPath; right images).
std::optional<std::string> DisparityTruthPath(StereoLayout layout, const std::string& root,
                                              const ImageId& id);

}  // namespace depth_hints
