#include "eval/layout_truth.h"

#include <stdexcept>

#include "eval/disparity_ground_truth.h"

namespace depth_hints {

const LayoutTruth& LayoutTruthOf(StereoLayout layout) {
  static const LayoutTruth kKitti2015{
      "KITTI 2015 disp_occ_0 (left images; the layout has no right ground truth)",
      BadPixelRule::KittiD1(), &ReadKitti16BitPng};
  static const LayoutTruth kMiddlebury2014{
      "Middlebury 2014 disp0GT.pfm (left images; no right ground truth)",
      BadPixelRule::Middlebury(2.f), &ReadPfmDisparity};
  switch (layout) {
    case StereoLayout::kKitti2015:
      return kKitti2015;
    case StereoLayout::kMiddlebury2014:
      return kMiddlebury2014;
    case StereoLayout::kKittiRaw:
      break;
  }
  throw std::invalid_argument(
      "the kitti-raw layout has no disparity ground truth (its hints are scored against LiDAR "
      "depth)");
}

}  // namespace depth_hints
