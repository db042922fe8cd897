#include "stereo/native_sgbm.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "stereo/sgbm_kernels.h"
#include "stereo/speckle_filter.h"

namespace depth_hints {
namespace {

// The largest pixel cost: 3 clipped Sobel planes (at most 2 * ftzero each) and 3 intensity
// planes (at most 255 >> 2), summed over the (2 * half_window + 1)^2 window.
int MaxWindowCost(int ftzero, int half_window) {
  const int side = 2 * half_window + 1;
  return side * side * (3 * 2 * ftzero + 3 * (255 >> 2));
}

// OpenCV's normalisation of the common parameters (computeDisparitySGBM).
sgbm_kernels::KernelParams Normalise(const SgbmCommonParams& c) {
  sgbm_kernels::KernelParams p;
  p.p1 = c.p1 > 0 ? c.p1 : 2;
  p.p2 = std::max(c.p2 > 0 ? c.p2 : 5, p.p1 + 1);
  p.uniqueness_ratio = c.uniqueness_ratio >= 0 ? c.uniqueness_ratio : 10;
  p.disp12_max_diff = c.disp12_max_diff > 0 ? c.disp12_max_diff : 1;
  p.ftzero = std::max(c.pre_filter_cap, 15) | 1;
  return p;
}

int HalfWindowOf(const SweepSetting& s) { return (s.block_size > 0 ? s.block_size : 5) / 2; }

}  // namespace

NativeSweep::NativeSweep(const SweepConfig& config, std::vector<int> run_settings, KernelIsa isa)
    : config_(config), run_settings_(std::move(run_settings)), isa_(isa) {}

bool NativeSweep::Handles(int run, cv::Size size, int type) const {
  const SweepSetting& s = config_.settings.at(run_settings_.at(run));
  const SgbmCommonParams& c = config_.common;
  const sgbm_kernels::KernelParams p = Normalise(c);
  const int half_window = HalfWindowOf(s);
  const int max_cost = MaxWindowCost(p.ftzero, half_window);
  // Paths stay below max_cost + P2 and S, their sum over 5 directions, must not saturate; a
  // path value of 32767 - P1 then never wins a minimum (the kernels pad with it).
  const bool no_saturation =
      5 * (max_cost + p.p2) < 32767 && max_cost + 2 * p.p2 + p.p1 < 32767 && p.ftzero <= 127;
  const int width1 = size.width - s.num_disparities;
  return type == CV_8UC3 && c.min_disparity == 0 && s.num_disparities > 0 &&
         half_window <= sgbm_kernels::kMaxHalfWindow && s.num_disparities % 16 == 0 &&
         p.uniqueness_ratio < 100 && no_saturation && size.height > 0 &&
         (width1 <= 0 || width1 > half_window);
}

void NativeSweep::MatchInto(const cv::Mat& left_rgb, const cv::Mat& right_rgb, Side side,
                            std::vector<cv::Mat>* runs) const {
  CV_Assert(left_rgb.size() == right_rgb.size() && left_rgb.type() == right_rgb.type());
  std::vector<int> handled;
  for (int run = 0; run < static_cast<int>(run_settings_.size()); ++run) {
    if (Handles(run, left_rgb.size(), left_rgb.type())) handled.push_back(run);
  }
  if (handled.empty()) return;

  // Right-view disparities: match the flipped pair with the flipped right image as the left
  // input, then flip the result back (as SweepMatcher does with OpenCV).
  cv::Mat base, other;
  if (side == Side::kRight) {
    cv::flip(right_rgb, base, 1);
    cv::flip(left_rgb, other, 1);
  } else {
    base = left_rgb;
    other = right_rgb;
  }
  const int width = base.cols, height = base.rows;
  std::vector<cv::Mat> raw(handled.size());
  std::vector<sgbm_kernels::KernelSetting> settings(handled.size());
  for (size_t k = 0; k < handled.size(); ++k) {
    const SweepSetting& s = config_.settings[run_settings_[handled[k]]];
    raw[k].create(height, width, CV_16SC1);
    settings[k].num_disparities = s.num_disparities;
    settings[k].half_window = HalfWindowOf(s);
    settings[k].raw = raw[k].ptr<int16_t>();
  }
  sgbm_kernels::KernelInput input;
  input.left = base.ptr<uint8_t>();
  input.right = other.ptr<uint8_t>();
  input.left_step = base.step;
  input.right_step = other.step;
  input.width = width;
  input.height = height;
  input.params = Normalise(config_.common);
  input.settings = settings.data();
  input.num_settings = static_cast<int>(settings.size());

  std::vector<int16_t>& workspace = workspaces_.local();
  auto run_kernels = [&](size_t (*elements)(const sgbm_kernels::KernelInput&),
                         void (*match)(const sgbm_kernels::KernelInput&, int16_t*)) {
    const size_t needed = elements(input);
    if (workspace.size() < needed) workspace.resize(needed);
    match(input, workspace.data());
  };
#if DEPTH_HINTS_HAS_AVX2_KERNELS
  if (UsesAvx2Kernels(isa_)) {
    run_kernels(sgbm_kernels::avx2::WorkspaceElements, sgbm_kernels::avx2::MatchSettings);
  } else
#endif
  {
    run_kernels(sgbm_kernels::baseline::WorkspaceElements, sgbm_kernels::baseline::MatchSettings);
  }

  // compute()'s post-processing: a 3x3 median, then the speckle filter.
  const SgbmCommonParams& c = config_.common;
  SpeckleWorkspace speckle_workspace;
  for (size_t k = 0; k < handled.size(); ++k) {
    cv::Mat disparity;
    cv::medianBlur(raw[k], disparity, 3);
    if (c.speckle_window_size > 0) {
      FilterSpeckles(disparity, static_cast<int16_t>((c.min_disparity - 1) * 16),
                     c.speckle_window_size, 16 * c.speckle_range, &speckle_workspace);
    }
    if (side == Side::kRight) cv::flip(disparity, disparity, 1);
    (*runs)[handled[k]] = disparity;
  }
}

}  // namespace depth_hints
