#include "train/network_evaluation.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "dataset/calibration.h"
#include "dataset/kitti_layout.h"
#include "eval/disparity_ground_truth.h"
#include "eval/ground_truth_error.h"
#include "eval/lidar_ground_truth.h"
#include "image/image_io.h"
#include "synthetic/synthetic_sequence.h"

namespace depth_hints {
namespace {

struct Truth {
  cv::Mat depth;      // CV_32FC1 metres, 0 = none
  cv::Mat thin_mask;  // synthetic only
  double focal_baseline = 0;
};

double Median(std::vector<float> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

class NetworkEvaluator {
 public:
  NetworkEvaluator(const DepthPredictor& predictor, const NetworkEvaluationOptions& options)
      : predictor_(predictor), options_(options), calibrations_(options.kitti_root) {}

  std::optional<Truth> LoadTruth(const ImageId& id) {
    Truth truth;
    if (options_.truth == GroundTruthSource::kLidar) {
      const auto lidar =
          LoadLidarGroundTruth(options_.kitti_root, id, calibrations_.OfSequence(id.sequence));
      if (!lidar) return std::nullopt;
      truth.depth = lidar->depth;
      truth.focal_baseline = lidar->focal_baseline;
      return truth;
    }
    const std::filesystem::path sequence = std::filesystem::path(options_.kitti_root) / id.sequence;
    const std::string stem = FrameFileStem(id.frame) + ".png";
    const std::string disparity_path =
        (sequence / GroundTruthDisparityFolder(id.side) / stem).string();
    if (!std::filesystem::exists(disparity_path)) return std::nullopt;
    const cv::Mat disparity = ReadKitti16BitPng(disparity_path);
    const std::string mask_path = (sequence / ThinMaskFolder(id.side) / stem).string();
    truth.thin_mask = cv::imread(mask_path, cv::IMREAD_GRAYSCALE);
    if (truth.thin_mask.size() != disparity.size()) {
      throw GroundTruthError(mask_path + ": missing, or not the size of " + disparity_path);
    }
    SyntheticSequenceOptions camera_options;
    camera_options.width = disparity.cols;
    camera_options.height = disparity.rows;
    const SyntheticCamera camera = SyntheticSequenceCamera(camera_options);
    truth.focal_baseline = camera.focal * camera.baseline;
    truth.depth = ConvertDepthDisparity(disparity, truth.focal_baseline);
    return truth;
  }

  ImageEvaluation Evaluate(const ImageId& id) {
    ImageEvaluation image;
    image.id = id;
    ScoreOrMarkFailed(image, [&] {
      const std::optional<Truth> truth = LoadTruth(id);
      if (!truth) {
        image.outcome = ImageOutcome::kNoGroundTruth;
        image.error = "no ground truth";
        return;
      }
      const auto path = FindKittiImage(options_.kitti_root, id.sequence, id.frame, id.side);
      if (!path) {
        throw std::runtime_error(
            "no image " + KittiImageStem(options_.kitti_root, id.sequence, id.frame, id.side) +
            ".png/.jpg");
      }
      cv::Mat depth =
          predictor_.PredictDepth(ReadRgbImage(*path), truth->depth.size(), options_.post_process);
      depth *= options_.median_scaling ? MedianRatio(depth, *truth) : kStereoScaleFactor;
      image.scores.push_back(
          ScoreDepth(depth, truth->depth, options_.protocol, truth->focal_baseline));
      if (options_.truth == GroundTruthSource::kSynthetic) {
        cv::Mat thin_truth = cv::Mat::zeros(truth->depth.size(), CV_32FC1);
        truth->depth.copyTo(thin_truth, truth->thin_mask);
        image.scores.push_back(
            ScoreDepth(depth, thin_truth, options_.protocol, truth->focal_baseline));
      }
    });
    return image;
  }

 private:
  // monodepth2's median scaling over the pixels the protocol scores.
  double MedianRatio(const cv::Mat& depth, const Truth& truth) const {
    const cv::Mat mask = EvaluationMask(truth.depth, options_.protocol);
    std::vector<float> predicted, actual;
    for (int y = 0; y < mask.rows; ++y) {
      for (int x = 0; x < mask.cols; ++x) {
        if (!mask.at<uint8_t>(y, x)) continue;
        predicted.push_back(depth.at<float>(y, x));
        actual.push_back(truth.depth.at<float>(y, x));
      }
    }
    return predicted.empty() ? kStereoScaleFactor : Median(actual) / Median(predicted);
  }

  const DepthPredictor& predictor_;
  const NetworkEvaluationOptions& options_;
  KittiCalibrationCache calibrations_;
};

}  // namespace

std::string NetworkProtocolDescription(const NetworkEvaluationOptions& options) {
  return fmt::format(
      "Network depth ({}{}) against {}{}, {:g} < depth < {:g} m, predictions clamped",
      options.median_scaling ? "per-image median scaling"
                             : fmt::format("stereo scale factor {:g}", kStereoScaleFactor),
      options.post_process ? ", flip post-processing" : "",
      options.truth == GroundTruthSource::kLidar
          ? "Velodyne scans projected as in the Eigen protocol"
          : "the synthetic generator's exact depth (all pixels, and thin structures alone)",
      options.protocol.garg_crop ? ", Garg crop" : ", no crop", options.protocol.min_depth,
      options.protocol.max_depth);
}

DepthEvaluation EvaluateNetwork(const DepthPredictor& predictor, const std::vector<ImageId>& images,
                                const NetworkEvaluationOptions& options,
                                ProgressReporter* progress) {
  NetworkEvaluator evaluator(predictor, options);
  DepthEvaluation evaluation;
  evaluation.protocol = NetworkProtocolDescription(options);
  evaluation.sources = {"network"};
  if (options.truth == GroundTruthSource::kSynthetic) evaluation.sources.push_back("network thin");
  size_t failed = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    evaluation.images.push_back(evaluator.Evaluate(images[i]));
    failed += evaluation.images.back().outcome == ImageOutcome::kFailed;
    if (progress) progress->Update(i + 1, failed);
  }
  if (progress) progress->Finish(images.size(), failed);
  return evaluation;
}

}  // namespace depth_hints
