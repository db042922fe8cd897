#include "store/store_identity.h"

#include <fmt/format.h>

#include "dataset/input_text.h"
#include "store/store_attributes.h"

namespace depth_hints {

std::vector<std::pair<std::string, std::string>> AttributeValues(const StoreAttributes& a) {
  const HintCamera& camera = a.camera;
  const SgbmCommonParams& sgbm = a.sweep.common;
  return {{"size", fmt::format("{}x{}", camera.width, camera.height)},
          {"intrinsics", fmt::format("fx={:.9g} fy={:.9g} cx={:.9g} cy={:.9g}", camera.fx,
                                     camera.fy, camera.cx, camera.cy)},
          {"baseline", fmt::format("{:.9g}", camera.baseline)},
          {"sweep", FormatSweepSettings(a.sweep.settings)},
          {"sgbm", fmt::format("min_disparity={} p1={} p2={} disp12_max_diff={} "
                               "pre_filter_cap={} uniqueness_ratio={} speckle_window_size={} "
                               "speckle_range={}",
                               sgbm.min_disparity, sgbm.p1, sgbm.p2, sgbm.disp12_max_diff,
                               sgbm.pre_filter_cap, sgbm.uniqueness_ratio, sgbm.speckle_window_size,
                               sgbm.speckle_range)},
          {"tool_version", a.tool_version},
          {"source_root", a.source_root},
          {"split_path", a.split_path},
          {"split_sha256", a.split_sha256},
          {"hole_rule", NameOf(a.holes.rule)},
          {"inverse_intrinsics", a.inverse_intrinsics},
          {"confidence_threshold", std::to_string(a.holes.min_confidence)},
          {"confidence_scale", a.confidence_scale},
          {"cross_check_pixels", fmt::format("{:.9g}", a.cross_check_pixels)},
          {"codec", NameOf(a.codec)},
          {"extra_candidates", a.extra_candidates},
          {"extra_candidates_only", a.extra_candidates_only ? "true" : "false"}};
}

std::string AttributeDifference(const StoreAttributes& a, const std::string& a_label,
                                const StoreAttributes& b, const std::string& b_label) {
  const auto values_a = AttributeValues(a);
  const auto values_b = AttributeValues(b);
  for (size_t i = 0; i < values_a.size(); ++i) {
    if (values_a[i].second != values_b[i].second) {
      return fmt::format("{} is '{}' in {} but '{}' in {}", values_a[i].first,
                         ShortText(values_a[i].second), a_label, ShortText(values_b[i].second),
                         b_label);
    }
  }
  return "";
}

}  // namespace depth_hints
