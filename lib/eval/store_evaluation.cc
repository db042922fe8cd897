#include "eval/store_evaluation.h"

#include <fmt/format.h>

#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "dataset/calibration.h"
#include "eval/ground_truth_error.h"
#include "eval/hint_depth.h"
#include "eval/lidar_ground_truth.h"
#include "image/stereo_pair.h"
#include "stereo/sgbm_sweep.h"

namespace depth_hints {
namespace {

// "2x64=3x64": the settings that share run `run`.
std::string RunName(const SweepConfig& sweep, const SweepPlan& plan, int run) {
  std::string name;
  for (size_t setting = 0; setting < sweep.settings.size(); ++setting) {
    if (plan.run_of_setting[setting] != run) continue;
    if (!name.empty()) name += "=";
    name += FormatSweepSettings({sweep.settings[setting]});
  }
  return name;
}

class StoreEvaluator {
 public:
  StoreEvaluator(const HintStoreReader& store, const StoreEvaluationOptions& options)
      : store_(store),
        options_(options),
        root_(options.kitti_root.empty() ? store.source_root() : options.kitti_root),
        matcher_(store.sweep()),
        calibrations_(root_) {}

  std::vector<std::string> Sources() const {
    std::vector<std::string> sources = {"fused"};
    if (options_.per_setting) {
      for (size_t run = 0; run < matcher_.plan().setting_of_run.size(); ++run) {
        sources.push_back(RunName(matcher_.config(), matcher_.plan(), static_cast<int>(run)));
      }
    }
    if (!options_.reference_hints_dir.empty()) sources.push_back("reference");
    return sources;
  }

  ImageEvaluation Evaluate(size_t row) {
    const ImageRecord& record = store_.record(row);
    ImageEvaluation image;
    image.id = record.id;
    if (record.status != ImageStatus::kDone) {
      image.outcome = ImageOutcome::kNoHint;
      image.error = record.error.empty() ? "not generated" : record.error;
      return image;
    }
    ScoreOrMarkFailed(image, [&] {
      const KittiCalibration& calibration = calibrations_.OfSequence(record.id.sequence);
      const std::optional<LidarGroundTruth> truth =
          LoadLidarGroundTruth(root_, record.id, calibration);
      if (!truth) {
        image.outcome = ImageOutcome::kNoGroundTruth;
        image.error = "no " + VelodyneScanPath(root_, record.id);
        return;
      }
      const cv::Size size = truth->depth.size();
      if (size != cv::Size(record.source_width, record.source_height)) {
        throw GroundTruthError(
            fmt::format("the image is {}x{} but the calibration's rectified size is {}x{}",
                        record.source_width, record.source_height, size.width, size.height));
      }
      const auto score_disparity = [&](const cv::Mat& raw_disparity) {
        return ScoreDepth(
            ConvertDepthDisparity(DisparityAtSize(raw_disparity, size), truth->focal_baseline),
            truth->depth, options_.protocol, truth->focal_baseline);
      };
      image.scores.push_back(score_disparity(store_.ReadHint(row).disparity));
      if (options_.per_setting) {
        const HintCamera& camera = store_.camera();
        const StereoPair pair =
            LoadStereoPair(root_, record.id, cv::Size(camera.width, camera.height));
        for (const cv::Mat& run : matcher_.MatchAll(pair.left, pair.right, record.id.side)) {
          image.scores.push_back(score_disparity(run));
        }
      }
      if (!options_.reference_hints_dir.empty()) {
        image.scores.push_back(ScoreReferenceHint(record.id, *truth));
      }
    });
    return image;
  }

 private:
  std::optional<DepthScore> ScoreReferenceHint(const ImageId& id, const LidarGroundTruth& truth) {
    const std::string path = ReferenceHintPath(options_.reference_hints_dir, id);
    std::error_code error;
    if (!std::filesystem::exists(path, error)) return std::nullopt;
    const cv::Mat hint = ReadReferenceHint(path);
    const cv::Size size = truth.depth.size();
    cv::Mat depth;
    cv::resize(hint, depth, size, 0, 0, cv::INTER_NEAREST);
    depth *= MetricScaleOfHintDepth(HintCamera::Reference(hint.cols, hint.rows), size.width,
                                    truth.focal_baseline);
    return ScoreDepth(depth, truth.depth, options_.protocol, truth.focal_baseline);
  }

  const HintStoreReader& store_;
  const StoreEvaluationOptions& options_;
  const std::string root_;
  const SweepMatcher matcher_;
  KittiCalibrationCache calibrations_;
};

}  // namespace

std::string LidarProtocolDescription(const DepthProtocol& protocol) {
  return fmt::format(
      "Ground truth: Velodyne scans projected as in the Eigen protocol (depth = LiDAR x, pixel = "
      "round - 1, nearest point wins){}, {:g} < depth < {:g} m{}; hints as metric depth "
      "fx * baseline / disparity at the source size",
      protocol.garg_crop ? ", Garg crop" : ", no crop", protocol.min_depth, protocol.max_depth,
      protocol.clamp_predictions ? ", predictions clamped to that range" : "");
}

DepthEvaluation EvaluateStore(const HintStoreReader& store, const StoreEvaluationOptions& options,
                              ProgressReporter* progress) {
  StoreEvaluator evaluator(store, options);
  DepthEvaluation evaluation;
  evaluation.protocol = LidarProtocolDescription(options.protocol);
  evaluation.sources = evaluator.Sources();
  size_t failed = 0;
  for (size_t row = 0; row < store.size(); ++row) {
    evaluation.images.push_back(evaluator.Evaluate(row));
    failed += evaluation.images.back().outcome == ImageOutcome::kFailed;
    if (progress) progress->Update(row + 1, failed);
  }
  if (progress) progress->Finish(store.size(), failed);
  return evaluation;
}

}  // namespace depth_hints
