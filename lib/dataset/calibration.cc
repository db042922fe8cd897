#include "dataset/calibration.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

#include "dataset/input_text.h"

namespace depth_hints {
namespace {

// <root>/<date>/calib_cam_to_cam.txt and calib_velo_to_cam.txt of "<date>/<drive>".
std::pair<std::string, std::string> DayFiles(const std::string& kitti_root,
                                             const std::string& sequence) {
  const std::filesystem::path folder =
      std::filesystem::path(kitti_root) / sequence.substr(0, sequence.find('/'));
  return {(folder / "calib_cam_to_cam.txt").string(), (folder / "calib_velo_to_cam.txt").string()};
}

bool BothExist(const std::string& first, const std::string& second) {
  std::error_code error;
  return std::filesystem::exists(first, error) && std::filesystem::exists(second, error);
}

// Far beyond any camera; keeps image sizes well inside int.
constexpr int kMaxImageSide = 1 << 20;

// "key: v1 v2 ..." lines whose values are all numbers; other lines (calib_time) are skipped.
class CalibrationFile {
 public:
  explicit CalibrationFile(const std::string& path) : path_(path) {
    std::ifstream file(path);
    if (!file) throw CalibrationError(fmt::format("{}: cannot open the calibration file", path));
    std::string line;
    std::map<std::string, size_t> line_of_key;
    for (size_t number = 1; std::getline(file, line); ++number) {
      const size_t colon = line.find(':');
      if (colon == std::string::npos) continue;
      const std::string key = line.substr(0, colon);
      // Which of two values is meant cannot be told: neither is taken.
      if (const auto [first, is_new] = line_of_key.try_emplace(key, number); !is_new) {
        throw CalibrationError(fmt::format("{}:{}: key '{}' is given again (first on line {})",
                                           path, number, ShortText(key, 80), first->second));
      }
      std::vector<double> numbers;
      if (ParseNumbers(line.substr(colon + 1), &numbers)) values_[key] = std::move(numbers);
    }
    if (file.bad()) throw CalibrationError(fmt::format("{}: read error", path));
  }

  // The numbers of `key`; throws unless there are exactly `count`.
  const std::vector<double>& Numbers(const std::string& key, size_t count) const {
    const auto found = values_.find(key);
    if (found == values_.end()) {
      throw CalibrationError(fmt::format("{}: no numeric value '{}'", path_, key));
    }
    if (found->second.size() != count) {
      throw CalibrationError(fmt::format("{}: '{}' has {} numbers, expected {}", path_, key,
                                         found->second.size(), count));
    }
    return found->second;
  }

  template <int kRows, int kCols>
  cv::Matx<double, kRows, kCols> Matrix(const std::string& key) const {
    const std::vector<double>& numbers = Numbers(key, kRows * kCols);
    return cv::Matx<double, kRows, kCols>(numbers.data());
  }

  cv::Size Size(const std::string& key) const {
    const std::vector<double>& numbers = Numbers(key, 2);
    // Checked before the conversion: a double out of int's range does not convert.
    const auto is_side = [](double value) {
      return value >= 1.0 && value <= kMaxImageSide && value == std::floor(value);
    };
    if (!is_side(numbers[0]) || !is_side(numbers[1])) {
      throw CalibrationError(fmt::format("{}: '{}' is not a positive image size of at most {} px",
                                         path_, key, kMaxImageSide));
    }
    return cv::Size(static_cast<int>(numbers[0]), static_cast<int>(numbers[1]));
  }

 private:
  // True when `text` is one or more numbers separated by blanks.
  static bool ParseNumbers(const std::string& text, std::vector<double>* numbers) {
    const char* position = text.data();
    const char* const end = text.data() + text.size();
    while (true) {
      while (position < end && (*position == ' ' || *position == '\t' || *position == '\r')) {
        ++position;
      }
      if (position == end) return !numbers->empty();
      double value = 0.0;
      const auto [next, error] = std::from_chars(position, end, value);
      if (error != std::errc() || (next < end && *next != ' ' && *next != '\t' && *next != '\r')) {
        return false;
      }
      numbers->push_back(value);
      position = next;
    }
  }

  std::string path_;
  std::map<std::string, std::vector<double>> values_;
};

int Index(Side side) { return side == Side::kLeft ? 0 : 1; }

}  // namespace

const cv::Matx34d& KittiCalibration::Projection(Side side) const {
  return rectified_projection[Index(side)];
}

cv::Size KittiCalibration::ImageSize(Side side) const { return rectified_size[Index(side)]; }

cv::Matx34d KittiCalibration::VelodyneToImage(Side side) const {
  cv::Matx44d rectify = cv::Matx44d::eye();
  cv::Matx44d velodyne_to_camera = cv::Matx44d::eye();
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      rectify(row, col) = rectifying_rotation(row, col);
      velodyne_to_camera(row, col) = velodyne_rotation(row, col);
    }
    velodyne_to_camera(row, 3) = velodyne_translation[row];
  }
  return (Projection(side) * rectify) * velodyne_to_camera;
}

double KittiCalibration::FocalLength(Side side) const { return Projection(side)(0, 0); }

double KittiCalibration::Baseline() const {
  const cv::Matx34d& left = Projection(Side::kLeft);
  return (left(0, 3) - Projection(Side::kRight)(0, 3)) / left(0, 0);
}

double KittiCalibration::FocalBaseline(Side side) const { return FocalLength(side) * Baseline(); }

KittiCalibration ReadKittiCalibration(const std::string& cam_to_cam_path,
                                      const std::string& velo_to_cam_path) {
  const CalibrationFile cameras(cam_to_cam_path);
  const CalibrationFile velodyne(velo_to_cam_path);
  KittiCalibration calibration;
  calibration.rectified_projection = {cameras.Matrix<3, 4>("P_rect_02"),
                                      cameras.Matrix<3, 4>("P_rect_03")};
  calibration.rectified_size = {cameras.Size("S_rect_02"), cameras.Size("S_rect_03")};
  calibration.rectifying_rotation = cameras.Matrix<3, 3>("R_rect_00");
  calibration.velodyne_rotation = velodyne.Matrix<3, 3>("R");
  calibration.velodyne_translation = cv::Vec3d(velodyne.Numbers("T", 3).data());
  for (const Side side : {Side::kLeft, Side::kRight}) {
    if (!(calibration.FocalLength(side) > 0.0)) {
      throw CalibrationError(fmt::format("{}: P_rect_0{} has no positive focal length",
                                         cam_to_cam_path, side == Side::kLeft ? 2 : 3));
    }
  }
  if (!(calibration.Baseline() > 0.0)) {
    throw CalibrationError(fmt::format(
        "{}: camera 3 is not to the right of camera 2 (P_rect_02/P_rect_03 give baseline {})",
        cam_to_cam_path, calibration.Baseline()));
  }
  return calibration;
}

KittiCalibration ReadKittiCalibrationOfSequence(const std::string& kitti_root,
                                                const std::string& sequence) {
  const auto [cam_to_cam, velo_to_cam] = DayFiles(kitti_root, sequence);
  return ReadKittiCalibration(cam_to_cam, velo_to_cam);
}

StereoCalibration ColourPairCalibration(const KittiCalibration& kitti,
                                        const std::string& cam_to_cam_path) {
  StereoCalibration calibration;
  calibration.fx = kitti.FocalLength(Side::kLeft);
  calibration.baseline = kitti.Baseline();
  calibration.doffs = kitti.Projection(Side::kRight)(0, 2) - kitti.Projection(Side::kLeft)(0, 2);
  const std::string problem = CalibrationProblem(calibration);
  if (!problem.empty()) {
    throw CalibrationError(fmt::format("{}: the colour pair's calibration cannot be used: {}",
                                       cam_to_cam_path, problem));
  }
  return calibration;
}

std::optional<StereoCalibration> ReadKittiColourPairCalibration(
    const std::string& cam_to_cam_path, const std::string& velo_to_cam_path) {
  if (!BothExist(cam_to_cam_path, velo_to_cam_path)) return std::nullopt;
  return ColourPairCalibration(ReadKittiCalibration(cam_to_cam_path, velo_to_cam_path),
                               cam_to_cam_path);
}

const KittiCalibrationCache::Day& KittiCalibrationCache::DayOf(const std::string& sequence) {
  const auto [found, is_new] = by_date_.try_emplace(sequence.substr(0, sequence.find('/')));
  Day& day = found->second;
  if (is_new) {
    const auto [cam_to_cam, velo_to_cam] = DayFiles(root_, sequence);
    day.cam_to_cam_path = cam_to_cam;
    day.present = BothExist(cam_to_cam, velo_to_cam);
    try {
      day.calibration = ReadKittiCalibration(cam_to_cam, velo_to_cam);
    } catch (const CalibrationError& error) {
      day.error = error.what();
    }
  }
  return day;
}

const KittiCalibration& KittiCalibrationCache::OfSequence(const std::string& sequence) {
  const Day& day = DayOf(sequence);
  if (!day.calibration) throw CalibrationError(day.error);
  return *day.calibration;
}

std::optional<StereoCalibration> KittiCalibrationCache::ColourPairOf(const std::string& sequence) {
  const Day& day = DayOf(sequence);
  if (!day.present) return std::nullopt;
  return ColourPairCalibration(OfSequence(sequence), day.cam_to_cam_path);
}

}  // namespace depth_hints
