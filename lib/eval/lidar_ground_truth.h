// LiDAR ground-truth depth for KITTI raw images: the frame's Velodyne scan projected into camera
// 2 or 3 as the monodepth family's Eigen protocol does it (kitti_utils.generate_depth_map called
// by export_gt_depth.py): points with x >= 0 in the Velodyne frame, image = P_rect_0X * R_rect_00
// * [R|T] * point, pixel (round(u) - 1, round(v) - 1) with numpy's half-to-even rounding, kept
// inside the image, depth = the point's Velodyne x, the smallest depth wins a pixel.
// One difference: the reference finds repeated pixels with the linear index row * (W - 1) + col
// - 1, which also merges pixel (r, W-1) with (r+1, 0); that touches only columns 0 and W-1,
// which the Garg crop always removes, and is not reproduced.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dataset/calibration.h"
#include "dataset/image_id.h"
#include "dataset/kitti_layout.h"

namespace depth_hints {

// How points become pixels and depths.
struct LidarProjection {
  int pixel_offset = -1;  // added to round(u), round(v)
  bool velodyne_x_depth =
      true;  // depth = Velodyne x; false: the projected point's third coordinate

  // The monodepth family's Eigen protocol (the default).
  static LidarProjection Eigen() { return {-1, true}; }
  // KITTI depth completion's velodyne_raw maps: no pixel offset, camera depth (measured).
  static LidarProjection KittiDepthCompletion() { return {0, false}; }
};

// The most points a scan may hold (16 MB): eight times the largest KITTI scan (about 120000
// points, 1.9 MB), checked from the file size before anything is allocated.
constexpr long kMaxVelodynePoints = 1000000;

// A Velodyne scan: float32 (x, y, z, reflectance) per point, as CV_32FC4 N x 1.
// Throws GroundTruthError naming the file when it is missing, unreadable, not a whole number
// of 16-byte points or more than kMaxVelodynePoints.
cv::Mat ReadVelodyneScan(const std::string& path);

// Depth map (CV_32FC1 metres, 0 = no point) of a scan seen by camera `side` at `size`.
cv::Mat ProjectVelodyneScan(const cv::Mat& scan, const KittiCalibration& calibration, Side side,
                            cv::Size size, const LidarProjection& projection = {});

struct LidarGroundTruth {
  cv::Mat depth;                // CV_32FC1 metres at the camera's rectified size, 0 = none
  double focal_baseline = 0.0;  // fx * baseline of the image's camera (pixels x metres)
};

// The Eigen-protocol ground truth of an image; nullopt when the frame has no Velodyne scan.
// Throws GroundTruthError for a scan that exists but cannot be read.
std::optional<LidarGroundTruth> LoadLidarGroundTruth(const std::string& kitti_root,
                                                     const ImageId& id,
                                                     const KittiCalibration& calibration);

}  // namespace depth_hints
