// Internal to lib/dataset's stereo layouts: the checks and line building every layout's reader
// shares (reading a file whole, numbers, readable images, ManifestLine, the scan's hash).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dataset/stereo_manifest.h"

namespace depth_hints {

// The bytes of `path`; throws std::runtime_error "cannot read <what> <path>: <reason>".
std::string ReadWholeFile(const std::string& path, const char* what);

// `text` without leading and trailing blanks (spaces, tabs).
std::string_view TrimBlanks(std::string_view text);

// A finite number filling all of `text`.
std::optional<double> ParseNumber(std::string_view text);

// How manifests spell paths: absolute and lexically normal.
std::string AbsoluteNormal(const std::filesystem::path& path);

// Why the image file `path` cannot be read ("missing left image ..."), or empty when it can;
// `side` is "left" or "right".
std::string UnreadableReason(const char* side, const std::string& path);

// The error for the first of the pair's images that cannot be read, or empty.
std::string CheckImagesReadable(const ManifestPair& pair);

// A line of a manifest; text is kept as EscapeText shows it.
ManifestLine MakeLine(int line_number, std::string text, std::optional<ManifestPair> pair,
                      std::string error);

// A scanned pair, bad when its name cannot be a folder name or an image cannot be read.
ManifestLine ScannedLine(ManifestPair pair);

// A scanned pair that cannot be used (e.g. its calibration cannot be read), named by its name.
ManifestLine BadScannedLine(ManifestPair pair, std::string error);

// Hash of what a scan found: one "name,left,right" line per pair (errors included).
std::string ListingSha256(const std::vector<ManifestLine>& lines);

}  // namespace depth_hints
