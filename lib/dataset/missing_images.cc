#include "dataset/missing_images.h"

#include <filesystem>
#include <system_error>

namespace depth_hints {

namespace fs = std::filesystem;

bool ImagesMissing(const ManifestLine& line) {
  if (line.good() || !line.pair) return false;
  for (const std::string* path : {&line.pair->left_path, &line.pair->right_path}) {
    std::error_code error;
    const fs::file_status status = fs::symlink_status(*path, error);
    if (status.type() == fs::file_type::not_found) return true;
  }
  return false;
}

}  // namespace depth_hints
