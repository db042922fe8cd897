#include "eval/lidar_ground_truth.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "eval/ground_truth_error.h"

namespace depth_hints {

cv::Mat ReadVelodyneScan(const std::string& path) {
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) throw GroundTruthError(fmt::format("{}: cannot open the Velodyne scan", path));
  const std::streamoff bytes = file.tellg();
  constexpr std::streamoff kPointBytes = 4 * sizeof(float);
  if (bytes <= 0 || bytes % kPointBytes != 0) {
    throw GroundTruthError(fmt::format(
        "{}: not a Velodyne scan: {} bytes is not a positive multiple of {} (x, y, z, r float32)",
        path, bytes, kPointBytes));
  }
  if (bytes / kPointBytes > kMaxVelodynePoints) {
    throw GroundTruthError(fmt::format(
        "{}: not a Velodyne scan: {} bytes hold {} points, at most {} are read (a KITTI scan has "
        "about 120000)",
        path, bytes, bytes / kPointBytes, kMaxVelodynePoints));
  }
  cv::Mat scan(static_cast<int>(bytes / kPointBytes), 1, CV_32FC4);
  file.seekg(0);
  if (!file.read(reinterpret_cast<char*>(scan.data), bytes)) {
    throw GroundTruthError(fmt::format("{}: read error", path));
  }
  return scan;
}

cv::Mat ProjectVelodyneScan(const cv::Mat& scan, const KittiCalibration& calibration, Side side,
                            cv::Size size, const LidarProjection& projection) {
  CV_Assert(scan.type() == CV_32FC4 && scan.cols == 1);
  const cv::Matx34d to_image = calibration.VelodyneToImage(side);
  constexpr float kNoPoint = std::numeric_limits<float>::infinity();
  cv::Mat depth(size, CV_32FC1, cv::Scalar(kNoPoint));
  for (int i = 0; i < scan.rows; ++i) {
    const cv::Vec4f& point = scan.at<cv::Vec4f>(i);
    if (!(point[0] >= 0.f)) continue;
    const cv::Vec4d homogeneous(point[0], point[1], point[2], 1.0);
    double image[3];
    for (int row = 0; row < 3; ++row) {
      image[row] = to_image(row, 0) * homogeneous[0] + to_image(row, 1) * homogeneous[1] +
                   to_image(row, 2) * homogeneous[2] + to_image(row, 3) * homogeneous[3];
    }
    // std::nearbyint rounds half to even in the default rounding mode, as numpy's round.
    const double col = std::nearbyint(image[0] / image[2]) + projection.pixel_offset;
    const double row = std::nearbyint(image[1] / image[2]) + projection.pixel_offset;
    if (!(col >= 0.0 && row >= 0.0 && col < size.width && row < size.height)) continue;
    const float point_depth = projection.velodyne_x_depth ? point[0] : static_cast<float>(image[2]);
    float& pixel = depth.at<float>(static_cast<int>(row), static_cast<int>(col));
    pixel = std::min(pixel, point_depth);
  }
  // Pixels without a point, or won by a point behind the camera, have no depth.
  depth.setTo(0.f, (depth == kNoPoint) | (depth < 0.f));
  return depth;
}

std::optional<LidarGroundTruth> LoadLidarGroundTruth(const std::string& kitti_root,
                                                     const ImageId& id,
                                                     const KittiCalibration& calibration) {
  const std::string path = VelodyneScanPath(kitti_root, id);
  std::error_code error;
  if (!std::filesystem::exists(path, error)) return std::nullopt;
  LidarGroundTruth truth;
  truth.depth = ProjectVelodyneScan(ReadVelodyneScan(path), calibration, id.side,
                                    calibration.ImageSize(id.side));
  truth.focal_baseline = calibration.FocalBaseline(id.side);
  return truth;
}

}  // namespace depth_hints
