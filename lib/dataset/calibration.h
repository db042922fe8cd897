// The calibration of one KITTI raw recording day (<root>/<date>/calib_cam_to_cam.txt and
// calib_velo_to_cam.txt): the rectified colour cameras' projections and the Velodyne's pose.
#pragma once

#include <array>
#include <map>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "dataset/image_id.h"
#include "dataset/stereo_calibration.h"

namespace depth_hints {

// A calibration file that cannot be read or lacks a value; what() names the file and the key.
class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct KittiCalibration {
  std::array<cv::Matx34d, 2> rectified_projection;  // P_rect_02, P_rect_03 (index: Side)
  std::array<cv::Size, 2> rectified_size;           // S_rect_02, S_rect_03
  cv::Matx33d rectifying_rotation;                  // R_rect_00
  cv::Matx33d velodyne_rotation;                    // calib_velo_to_cam R
  cv::Vec3d velodyne_translation;                   // calib_velo_to_cam T (metres)

  const cv::Matx34d& Projection(Side side) const;
  cv::Size ImageSize(Side side) const;
  // P_rect_0X * R_rect_00 * [R|T]: Velodyne point (x, y, z, 1) to image (u*w, v*w, w).
  cv::Matx34d VelodyneToImage(Side side) const;
  // fx of the rectified camera (pixels).
  double FocalLength(Side side) const;
  // Distance between cameras 2 and 3 (metres): (P_rect_02[0,3] - P_rect_03[0,3]) / fx.
  double Baseline() const;
  // fx * baseline: metric depth = FocalBaseline / disparity in pixels of the rectified image.
  double FocalBaseline(Side side) const;
};

// Reads the two files. Throws CalibrationError naming the file when it cannot be read, or when a
// needed key is missing or does not hold the expected count of numbers.
KittiCalibration ReadKittiCalibration(const std::string& cam_to_cam_path,
                                      const std::string& velo_to_cam_path);

// The calibration of a sequence "<date>/<date>_drive_XXXX_sync": the files in <root>/<date>/.
KittiCalibration ReadKittiCalibrationOfSequence(const std::string& kitti_root,
                                                const std::string& sequence);

// The rectified colour pair (cameras 2 and 3) as a stereo pair: fx of camera 2, the baseline,
// and doffs from the principal points. Throws CalibrationError naming cam_to_cam_path when the
// pair cannot be used (CalibrationProblem).
StereoCalibration ColourPairCalibration(const KittiCalibration& kitti,
                                        const std::string& cam_to_cam_path);

// ColourPairCalibration of the two files; nullopt unless both exist. Throws CalibrationError
// naming the file when they cannot be read or the pair cannot be used.
std::optional<StereoCalibration> ReadKittiColourPairCalibration(
    const std::string& cam_to_cam_path, const std::string& velo_to_cam_path);

// The calibrations of a KITTI raw root, each recording day's files read once (a failure is
// remembered too), when first asked for. Not thread-safe.
class KittiCalibrationCache {
 public:
  explicit KittiCalibrationCache(std::string kitti_root) : root_(std::move(kitti_root)) {}
  // Of a sequence "<date>/<date>_drive_XXXX_sync"; throws as ReadKittiCalibrationOfSequence.
  const KittiCalibration& OfSequence(const std::string& sequence);
  // The colour pair of the sequence's day; nullopt when the day lacks either file. Throws
  // CalibrationError naming the file when they cannot be read or the pair cannot be used.
  std::optional<StereoCalibration> ColourPairOf(const std::string& sequence);

 private:
  struct Day {
    std::string cam_to_cam_path;
    bool present = false;  // both files exist
    std::optional<KittiCalibration> calibration;
    std::string error;  // why they cannot be read, when calibration is unset
  };
  const Day& DayOf(const std::string& sequence);

  std::string root_;
  std::map<std::string, Day> by_date_;
};

}  // namespace depth_hints
