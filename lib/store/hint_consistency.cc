#include "store/hint_consistency.h"

#include <fmt/format.h>

#include <limits>

#include "dataset/hint_camera.h"
#include "fusion/fusion.h"

namespace depth_hints {

HintConsistency CheckHintConsistency(const cv::Mat& disparity, const cv::Mat& setting,
                                     const SweepConfig& sweep, bool extra_candidate) {
  std::vector<int> raw_limit;  // SGBM's raw output stays below (min + num) * 16
  for (const SweepSetting& s : sweep.settings) {
    raw_limit.push_back((sweep.common.min_disparity + s.num_disparities) * kDisparityScale);
  }
  if (extra_candidate) raw_limit.push_back(std::numeric_limits<int16_t>::max() + 1);
  size_t hints = 0, negative = 0, hole_with_setting = 0, hint_without_setting = 0,
         unknown_setting = 0, beyond_range = 0;
  for (int y = 0; y < disparity.rows; ++y) {
    const int16_t* d = disparity.ptr<int16_t>(y);
    const uint8_t* s = setting.ptr<uint8_t>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      if (d[x] < 0 && d[x] != kZeroDisparityHole) {
        ++negative;
      } else if (d[x] <= 0) {
        hole_with_setting += s[x] != kHoleSetting;
      } else {
        ++hints;
        if (s[x] == kHoleSetting) {
          ++hint_without_setting;
        } else if (s[x] >= raw_limit.size()) {
          ++unknown_setting;
        } else {
          beyond_range += d[x] >= raw_limit[s[x]];
        }
      }
    }
  }
  HintConsistency result;
  const auto report = [&](size_t count, const std::string& what) {
    if (count > 0) result.problems.push_back(fmt::format("{} pixels {}", count, what));
  };
  report(negative, fmt::format("have a negative disparity other than {} (a hole whose winner "
                               "found disparity 0)",
                               kZeroDisparityHole));
  report(hole_with_setting,
         fmt::format("have no disparity but a setting other than {}", kHoleSetting));
  report(hint_without_setting,
         fmt::format("have a disparity but the hole setting {}", kHoleSetting));
  report(unknown_setting,
         fmt::format("name a setting the sweep of {} does not have", sweep.settings.size()));
  report(beyond_range, "have a disparity beyond the range of their winning setting");
  result.coverage = disparity.total() > 0
                        ? static_cast<double>(hints) / static_cast<double>(disparity.total())
                        : 0.0;
  return result;
}

}  // namespace depth_hints
