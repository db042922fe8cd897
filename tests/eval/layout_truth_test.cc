#include "eval/layout_truth.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "eval/disparity_evaluation.h"

namespace depth_hints {
namespace {

// Every layout of the registry either has its own ground truth and rule or is refused by name:
// none falls back to another layout's (kitti-raw was scored as Middlebury bad-2.0 before).
TEST(LayoutTruthTest, EveryLayoutHasItsOwnTruthOrIsRefused) {
  for (const NamedValue<StereoLayout>& info : RegistryOf<StereoLayout>()) {
    SCOPED_TRACE(info.name);
    if (info.value == StereoLayout::kKittiRaw) {
      EXPECT_THROW(LayoutTruthOf(info.value), std::invalid_argument);
      EXPECT_THROW(BadPixelRuleOf(info.value), std::invalid_argument);
      EXPECT_THROW(ReadDisparityTruth(info.value, "disp.png"), std::invalid_argument);
      continue;
    }
    const LayoutTruth& truth = LayoutTruthOf(info.value);
    EXPECT_NE(truth.read, nullptr);
    EXPECT_FALSE(std::string(truth.description).empty());
    EXPECT_EQ(BadPixelRuleOf(info.value).Name(), truth.rule.Name());
  }
  EXPECT_EQ(LayoutTruthOf(StereoLayout::kKitti2015).rule.Name(), "D1");
  EXPECT_EQ(LayoutTruthOf(StereoLayout::kMiddlebury2014).rule.Name(), "bad-2.0");
  EXPECT_NE(std::string(LayoutTruthOf(StereoLayout::kKitti2015).description),
            LayoutTruthOf(StereoLayout::kMiddlebury2014).description);
}

}  // namespace
}  // namespace depth_hints
