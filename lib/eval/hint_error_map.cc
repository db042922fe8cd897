#include "eval/hint_error_map.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "dataset/calibration.h"
#include "eval/depth_metrics.h"
#include "eval/disparity_evaluation.h"
#include "eval/ground_truth_error.h"
#include "eval/hint_depth.h"
#include "eval/lidar_ground_truth.h"

namespace depth_hints {
namespace {

// `error_of(hint, truth)` at each truth point of `truth` (> 0), gathered into a map of
// `hint_size`: NaN without a point, -1 for a point without a hint, else the largest error.
template <typename ErrorOf>
cv::Mat GatherErrors(const cv::Mat& hint, const cv::Mat& truth, cv::Size hint_size,
                     const ErrorOf& error_of) {
  cv::Mat gathered(hint_size, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  for (int y = 0; y < truth.rows; ++y) {
    const float* truth_row = truth.ptr<float>(y);
    const float* hint_row = hint.ptr<float>(y);
    float* out = gathered.ptr<float>(y * hint_size.height / truth.rows);
    for (int x = 0; x < truth.cols; ++x) {
      if (!(truth_row[x] > 0)) continue;
      const float error = hint_row[x] > 0 ? error_of(hint_row[x], truth_row[x]) : -1.f;
      float& pixel = out[x * hint_size.width / truth.cols];
      pixel = std::isnan(pixel) ? error : std::max(pixel, error);
    }
  }
  return gathered;
}

}  // namespace

std::optional<HintErrorMap> HintErrorAgainstTruth(const HintStoreReader& store, size_t row,
                                                  StereoLayout layout, const std::string& root) {
  const ImageRecord& record = store.record(row);
  const HintCamera& camera = store.camera();
  const cv::Size hint_size(camera.width, camera.height);
  const cv::Mat raw = store.ReadHint(row).disparity;
  switch (layout) {
    case StereoLayout::kKittiRaw: {
      std::error_code missing;  // no scan: no truth, whatever the calibration files
      if (!std::filesystem::exists(VelodyneScanPath(root, record.id), missing)) return std::nullopt;
      const std::optional<LidarGroundTruth> truth = LoadLidarGroundTruth(
          root, record.id, ReadKittiCalibrationOfSequence(root, record.id.sequence));
      if (!truth) return std::nullopt;
      const cv::Size size = truth->depth.size();
      if (size != cv::Size(record.source_width, record.source_height)) {
        throw GroundTruthError(
            fmt::format("the image is {}x{} but the calibration's rectified size is {}x{}",
                        record.source_width, record.source_height, size.width, size.height));
      }
      const cv::Mat depth =
          ConvertDepthDisparity(DisparityAtSize(raw, size), truth->focal_baseline);
      return HintErrorMap{
          fmt::format("abs rel of the hint's depth at the points of {}",
                      std::filesystem::path(VelodyneScanPath(root, record.id)).filename().string()),
          "abs rel", 0.25f,
          GatherErrors(depth, truth->depth, hint_size,
                       [](float hint, float truth) { return std::abs(hint - truth) / truth; })};
    }
    case StereoLayout::kKitti2015:
    case StereoLayout::kMiddlebury2014: {
      const std::optional<std::string> path = DisparityTruthPath(layout, root, record.id);
      std::error_code missing;
      if (!path || !std::filesystem::exists(*path, missing)) return std::nullopt;
      const cv::Mat truth = ReadDisparityTruth(layout, *path);
      return HintErrorMap{
          fmt::format("|hint - truth| in px at the points of {}",
                      std::filesystem::path(*path).filename().string()),
          "px", 4.f,
          GatherErrors(DisparityAtSize(raw, truth.size()), truth, hint_size,
                       [](float hint, float truth) { return std::abs(hint - truth); })};
    }
  }
  return std::nullopt;
}

}  // namespace depth_hints
