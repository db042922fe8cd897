// Stereo manifests: the rectified stereo pairs a job makes hints for, read from a CSV file or
// made from a ready layout (kitti-raw, kitti-2015, middlebury-2014).
//
// CSV manifest: a header row naming the columns (any order), then one pair per line:
//   id,left,right[,fx,baseline[,doffs]]
// id: the pair's unique name, a relative folder path that stays inside any folder it is joined
// to (UnsafeNameReason; a line with a NUL byte is bad). left, right: image paths, relative to the
// manifest's folder unless absolute. fx: focal length in pixels of the images as stored; baseline:
// metres between the cameras; doffs: x offset in pixels between the right and left principal points
// (Middlebury's doffs; 0 when empty), so that depth = fx * baseline / (disparity + doffs). fx and
// baseline come together or not at all. Fields may be double-quoted ("" is a quote inside quotes; a
// field cannot span lines). Blank lines are skipped; a UTF-8 byte order mark is ignored.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dataset/image_id.h"
#include "dataset/kitti_layout.h"
#include "dataset/split_list.h"
#include "dataset/stereo_calibration.h"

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

// Reads a CSV manifest. Bad lines are kept with their error; the images of good lines exist and
// are readable files. Throws std::runtime_error naming the file when it cannot be read or its
// header row is missing, lacks id/left/right, repeats a column or names an unknown one.
StereoManifest ReadStereoManifest(const std::string& path);

enum class StereoLayout { kKittiRaw, kKitti2015, kMiddlebury2014 };

struct StereoLayoutInfo {
  StereoLayout layout;
  const char* name;         // as given to --layout
  const char* description;  // one line for --help
};

// Every layout, in --help order.
const std::vector<StereoLayoutInfo>& StereoLayouts();
std::optional<StereoLayout> FindStereoLayout(std::string_view name);
const char* StereoLayoutName(StereoLayout layout);
// "<layout> layout of <root>": what a store made from a scanned layout records as its listing;
// LayoutOfListing reads the layout back (nullopt for any other text).
std::string LayoutListing(StereoLayout layout, const std::string& root);
std::optional<StereoLayout> LayoutOfListing(const std::string& listing);

// The KITTI layouts take the colour pair's calibration (fx and baseline from P_rect_02/03) from
// calib_cam_to_cam when it and its calib_velo_to_cam are present; a file that is present but
// unreadable makes the lines it calibrates bad.
// kitti-raw: one line per split line, the pair of its frame, only_side its side; calibration
// from <root>/<date>/calib_*.txt; the images of `extension` (see FindKittiImageFile: a frame
// with no such file, or with both kinds under kAuto, makes its line bad).
StereoManifest KittiRawManifest(const std::string& root, const SplitList& split,
                                ImageExtension extension = ImageExtension::kAuto);
// kitti-2015: <root>/{training,testing}/image_2/<name>.png with image_3/<name>.png, named
// "<training|testing>/<name>"; calibration from <split>/calib_cam_to_cam/<scene>.txt (and
// calib_velo_to_cam/) for <scene>_NN.png. Throws std::runtime_error when root has neither
// image_2 folder.
StereoManifest Kitti2015Manifest(const std::string& root);
// middlebury-2014: every folder under root holding im0.png and im1.png, named by its path under
// root; calibration from its calib.txt (cam0 fx, baseline in mm, doffs) when present. Throws
// std::runtime_error when root is not a folder or holds no such scene.
StereoManifest Middlebury2014Manifest(const std::string& root);

}  // namespace depth_hints
