// Scores a hint store's images against the LiDAR ground truth of their KITTI raw frames: the
// fused hints, optionally each distinct sweep run alone (recomputed with the store's sweep) and
// the reference precompute's .npy hints, all as metric depth at the source image size.
#pragma once

#include <string>

#include "eval/depth_evaluation.h"
#include "eval/depth_metrics.h"
#include "util/progress.h"
#include "store/hint_store_reader.h"

namespace depth_hints {

struct StoreEvaluationOptions {
  std::string kitti_root;           // empty: the store's source_root attribute
  bool per_setting = false;         // also score each distinct SGBM run of the sweep alone
  std::string reference_hints_dir;  // empty: no reference hints
  DepthProtocol protocol;
};

// Sources: "fused"; with per_setting one per distinct run of the store's sweep, named by its
// settings ("1x64", "2x64=3x64" for runs OpenCV shares); with reference hints "reference".
// Streams over the store (memory does not grow with the images beyond their scores). An image
// whose inputs cannot be used is kFailed with the reason; the others go on. `progress` may be
// null. Throws StoreError only if the store itself cannot be read.
DepthEvaluation EvaluateStore(const HintStoreReader& store, const StoreEvaluationOptions& options,
                              ProgressReporter* progress);

// The protocol line of a LiDAR evaluation.
std::string LidarProtocolDescription(const DepthProtocol& protocol);

}  // namespace depth_hints
