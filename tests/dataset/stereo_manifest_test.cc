// The ready layouts: their names and the listing text a store records.
#include "dataset/stereo_manifest.h"

#include <gtest/gtest.h>

namespace depth_hints {
namespace {

TEST(StereoLayout, Names) {
  EXPECT_EQ(ValueNamed<StereoLayout>("kitti-raw"), StereoLayout::kKittiRaw);
  EXPECT_EQ(ValueNamed<StereoLayout>("kitti-2015"), StereoLayout::kKitti2015);
  EXPECT_EQ(ValueNamed<StereoLayout>("middlebury-2014"), StereoLayout::kMiddlebury2014);
  EXPECT_FALSE(ValueNamed<StereoLayout>("middlebury"));
  for (const NamedValue<StereoLayout>& info : RegistryOf<StereoLayout>()) {
    EXPECT_EQ(ValueNamed<StereoLayout>(NameOf(info.value)), info.value);
  }
  EXPECT_EQ(RegistryOf<StereoLayout>().size(), 3u);
}

// A store records its layout in its listing text; evaluate reads it back from there.
TEST(StereoLayout, ListingNamesItsLayout) {
  for (const NamedValue<StereoLayout>& info : RegistryOf<StereoLayout>()) {
    EXPECT_EQ(LayoutOfListing(LayoutListing(info.value, "/data/a layout of b")), info.value);
  }
  EXPECT_FALSE(LayoutOfListing("/data/splits/eigen_full/train_files.txt"));
  EXPECT_FALSE(LayoutOfListing("kitti-2016 layout of /data"));
}

}  // namespace
}  // namespace depth_hints
