// Helpers of the stereo manifest and layout tests: files to read, and what a manifest says.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dataset/stereo_manifest.h"

namespace depth_hints {

inline void WriteFile(const std::filesystem::path& path, const std::string& bytes) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// The manifest's bad lines' errors, and the names of its good pairs.
inline std::vector<std::string> Errors(const StereoManifest& manifest) {
  std::vector<std::string> errors;
  for (const ManifestLine& line : manifest.lines) {
    if (!line.good()) errors.push_back(line.error);
  }
  return errors;
}

inline std::vector<std::string> PairNames(const StereoManifest& manifest) {
  std::vector<std::string> names;
  for (const ManifestLine& line : manifest.lines) {
    if (line.good()) names.push_back(line.pair->sequence);
  }
  return names;
}

// How the manifests spell a path: absolute and lexically normal.
inline std::string Normal(const std::filesystem::path& path) {
  return std::filesystem::absolute(path).lexically_normal().string();
}

inline std::string ThrownMessage(const std::function<void()>& run) {
  try {
    run();
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "(nothing thrown)";
}

}  // namespace depth_hints
