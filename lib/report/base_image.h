// Where the base image of a store row is on disk, for pictures: <root>/<image_path> when the
// store records the file it read (schema 3); for older stores, found again the way generate
// found it (a KITTI raw frame, a kitti-2015 or middlebury-2014 scan, a CSV manifest's line).
#pragma once

#include <map>
#include <optional>
#include <string>

#include "store/hint_store_reader.h"

namespace depth_hints {

struct BaseImage {
  std::optional<std::string> path;
  std::string error;  // set when path is not: what was looked for, where
};

class BaseImageFinder {
 public:
  // `root` replaces the store's source root when not empty. `store` must outlive this.
  BaseImageFinder(const HintStoreReader& store, std::string root);
  // The base image of `row`. Layouts and manifests are read at most once per finder.
  BaseImage Find(size_t row);

 private:
  BaseImage FromLayoutOrManifest(const ImageRecord& record);

  const HintStoreReader& store_;
  std::string root_;
  bool scanned_ = false;
  std::string scan_error_;
  std::map<std::string, std::pair<std::string, std::string>> pairs_;  // id -> left, right
};

}  // namespace depth_hints
