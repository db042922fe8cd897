#include "stereo/sgbm_sweep.h"

#include <tbb/parallel_for.h>

#include <map>
#include <stdexcept>
#include <utility>

namespace depth_hints {
namespace {

// OpenCV's effective window: blockSize 0 means 5, and only blockSize / 2 is used.
int HalfWindow(int block_size) { return (block_size > 0 ? block_size : 5) / 2; }

cv::Ptr<cv::StereoSGBM> CreateMatcher(const SweepConfig& config, int setting) {
  const SweepSetting& s = config.settings.at(setting);
  const SgbmCommonParams& c = config.common;
  return cv::StereoSGBM::create(c.min_disparity, s.num_disparities, s.block_size, c.p1, c.p2,
                                c.disp12_max_diff, c.pre_filter_cap, c.uniqueness_ratio,
                                c.speckle_window_size, c.speckle_range, cv::StereoSGBM::MODE_SGBM);
}

}  // namespace

template <>
const Registry<MatcherKind>& RegistryOf<MatcherKind>() {
  static const Registry<MatcherKind> registry = MakeRegistry<MatcherKind>([](MatcherKind kind) {
    switch (kind) {
      case MatcherKind::kOpenCv:
        return NamedValue<MatcherKind>{kind, "opencv", "OpenCV's StereoSGBM"};
      case MatcherKind::kNative:
        return NamedValue<MatcherKind>{kind, "native", "ours: the same bits, faster"};
    }
    return NamedValue<MatcherKind>{};
  });
  return registry;
}

SweepPlan PlanSweep(const SweepConfig& config) {
  SweepPlan plan;
  std::map<std::pair<int, int>, int> run_of_key;
  for (size_t setting = 0; setting < config.settings.size(); ++setting) {
    const SweepSetting& s = config.settings[setting];
    const auto key = std::make_pair(HalfWindow(s.block_size), s.num_disparities);
    auto [it, inserted] = run_of_key.emplace(key, static_cast<int>(plan.setting_of_run.size()));
    if (inserted) plan.setting_of_run.push_back(static_cast<int>(setting));
    plan.run_of_setting.push_back(it->second);
  }
  return plan;
}

SweepMatcher::SweepMatcher(const SweepConfig& config, MatcherKind kind, KernelIsa isa)
    : config_(config), plan_(PlanSweep(config)), kind_(kind) {
  if (kind_ == MatcherKind::kNative) {
    native_ = std::make_unique<NativeSweep>(config_, plan_.setting_of_run, isa);
  }
}

cv::Mat SweepMatcher::MatchRun(int run, const cv::Mat& left_rgb, const cv::Mat& right_rgb,
                               Side side) const {
  std::vector<cv::Ptr<cv::StereoSGBM>>& matchers = matchers_.local();
  if (matchers.empty()) matchers.resize(plan_.setting_of_run.size());
  cv::Ptr<cv::StereoSGBM>& matcher = matchers.at(run);
  if (!matcher) matcher = CreateMatcher(config_, plan_.setting_of_run.at(run));

  cv::Mat disparity;
  if (side == Side::kLeft) {
    matcher->compute(left_rgb, right_rgb, disparity);
    return disparity;
  }
  cv::Mat left_flipped, right_flipped, flipped_disparity;
  cv::flip(left_rgb, left_flipped, 1);
  cv::flip(right_rgb, right_flipped, 1);
  matcher->compute(right_flipped, left_flipped, flipped_disparity);
  cv::flip(flipped_disparity, disparity, 1);
  return disparity;
}

std::vector<cv::Mat> SweepMatcher::MatchAll(const cv::Mat& left_rgb, const cv::Mat& right_rgb,
                                            Side side) const {
  std::vector<cv::Mat> runs(plan_.setting_of_run.size());
  if (native_) native_->MatchInto(left_rgb, right_rgb, side, &runs);
  tbb::parallel_for(size_t{0}, runs.size(), [&](size_t run) {
    if (runs[run].empty()) runs[run] = MatchRun(static_cast<int>(run), left_rgb, right_rgb, side);
  });
  return runs;
}

}  // namespace depth_hints
