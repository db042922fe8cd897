// `generate --check`: what a run of the same options would make, found without decoding an
// image or writing anything. Reentrant.
#pragma once

#include <cstddef>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/generate_options.h"
#include "pipeline/generate_summary.h"

namespace depth_hints {

// What `generate --check` finds: the rows a run would make, from directory listings and image
// headers only (no image is decoded, nothing is written).
struct InputCheck {
  struct Group {
    std::string name;  // a KITTI sequence, or the part of a pair's id before its last '/'
    size_t present = 0, missing = 0;
  };
  std::vector<Group> groups;        // in listing order
  size_t present = 0, missing = 0;  // rows whose images are all there and readable, or not
  size_t skipped = 0;  // with skip_missing: lines left out, their images not there (not rows)
  std::vector<ImageFailure> problems;   // one per missing row
  std::optional<cv::Size> source_size;  // of the first present image (from its header)
  cv::Size hint_size;                   // what the store would hold
  size_t distinct_runs = 0;             // SGBM runs per image of the sweep
  // When nothing is found under a KITTI root: a folder one level up or down under which the
  // split's first images are.
  std::optional<std::string> suggested_root;
};
// Throws as RunGenerate does for bad options.
InputCheck CheckInputs(const GenerateOptions& options);

// "; the split's images are under ROOT: did you mean --kitti-root ROOT?", or "" without a root.
std::string SuggestedRootText(const std::optional<std::string>& root);

}  // namespace depth_hints
