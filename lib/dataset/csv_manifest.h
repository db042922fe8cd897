// The CSV layout: a stereo manifest file listing the pairs.
//
// A header row naming the columns (any order), then one pair per line:
//   id,left,right[,fx,baseline[,doffs]]
// id: the pair's unique name, a relative folder path that stays inside any folder it is joined
// to (UnsafeNameReason; a line with a NUL byte is bad). left, right: image paths, relative to the
// manifest's folder unless absolute. fx: focal length in pixels of the images as stored; baseline:
// metres between the cameras; doffs: x offset in pixels between the right and left principal points
// (Middlebury's doffs; 0 when empty), so that depth = fx * baseline / (disparity + doffs). fx and
// baseline come together or not at all. Fields may be double-quoted ("" is a quote inside quotes; a
// field cannot span lines). Blank lines are skipped; a UTF-8 byte order mark is ignored.
#pragma once

#include <string>

#include "dataset/stereo_manifest.h"

namespace depth_hints {

// Reads a CSV manifest. Bad lines are kept with their error; the images of good lines exist and
// are readable files. Throws std::runtime_error naming the file when it cannot be read or its
// header row is missing, lacks id/left/right, repeats a column or names an unknown one.
StereoManifest ReadStereoManifest(const std::string& path);

}  // namespace depth_hints
