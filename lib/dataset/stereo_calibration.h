// The calibration of a rectified stereo pair, as far as depth from disparity needs it.
// A plain value: safe to share between threads.
#pragma once

#include <cmath>
#include <string>

namespace depth_hints {

// depth = fx * baseline / (disparity + doffs), disparity in pixels of the source images.
struct StereoCalibration {
  double fx = 0.0;        // pixels at the source resolution, > 0
  double baseline = 0.0;  // metres, > 0
  double doffs = 0.0;     // right minus left principal point x, pixels (Middlebury's doffs)
};

// Why a calibration cannot be used once stored as float32 (as the store keeps it), or empty:
// fx and baseline must be positive normal float32 numbers (1e308 would become inf, 1e-320
// zero), doffs a finite one.
inline std::string CalibrationProblem(double fx, double baseline, double doffs) {
  const auto positive = [](double value) {
    const float stored = static_cast<float>(value);
    return std::isnormal(stored) && stored > 0.f;
  };
  if (!positive(fx)) return "fx " + std::to_string(fx) + " is not a positive float32 number";
  if (!positive(baseline)) {
    return "baseline " + std::to_string(baseline) + " is not a positive float32 number";
  }
  if (!std::isfinite(static_cast<float>(doffs))) {
    return "doffs " + std::to_string(doffs) + " is not a finite float32 number";
  }
  return {};
}
inline std::string CalibrationProblem(const StereoCalibration& calibration) {
  return CalibrationProblem(calibration.fx, calibration.baseline, calibration.doffs);
}

}  // namespace depth_hints
