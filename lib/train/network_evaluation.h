// Scores a trained network's depth on images with ground truth, with the evaluation library's
// protocol and reports (lib/eval): KITTI LiDAR (Eigen protocol) or the synthetic generator's
// exact disparity, overall and on its thin-structure pixels.
#pragma once

#include <string>
#include <vector>

#include "dataset/image_id.h"
#include "eval/depth_evaluation.h"
#include "eval/depth_metrics.h"
#include "train/depth_predictor.h"
#include "util/progress.h"

namespace depth_hints {

enum class GroundTruthSource {
  kLidar,      // the frame's Velodyne scan projected with the KITTI calibration
  kSynthetic,  // the generator's disparity_0X / thin_mask_0X maps (see synthetic_sequence.h)
};

struct NetworkEvaluationOptions {
  std::string kitti_root;
  GroundTruthSource truth = GroundTruthSource::kLidar;
  DepthProtocol protocol;       // the Eigen protocol: Garg crop, 80 m cap
  bool median_scaling = false;  // per image: times median(gt) / median(prediction)
  bool post_process = false;    // average with the flipped image's prediction
};

// Sources: "network" and, for synthetic ground truth, "network thin" (thin-structure pixels
// only). Predictions are depth times kStereoScaleFactor (or median scaled) at the ground
// truth's size. An image that cannot be read is kFailed with the reason; the others go on.
// `progress` may be null.
DepthEvaluation EvaluateNetwork(const DepthPredictor& predictor, const std::vector<ImageId>& images,
                                const NetworkEvaluationOptions& options,
                                ProgressReporter* progress);

// One line saying what was scored and how.
std::string NetworkProtocolDescription(const NetworkEvaluationOptions& options);

}  // namespace depth_hints
