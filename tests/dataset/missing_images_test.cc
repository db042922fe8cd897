#include "dataset/missing_images.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "dataset/kitti_layout.h"
#include "dataset/split_list.h"
#include "manifest_test_support.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

// Only a frame whose file is not there at all is missing; a file that is there but cannot be
// used (a folder by its name, a dangling link, a bad line) stays a failure.
TEST(ImagesMissing, OnlyAbsentFilesAreMissing) {
  const fs::path root = testing::MakeScratchDir("missing_images");
  const fs::path data = root / "2011_09_26/2011_09_26_drive_0001_sync";
  fs::create_directories(data / "image_02/data/0000000001.png");
  WriteFile(data / "image_03/data/0000000001.png", "x");
  WriteFile(data / "image_02/data/0000000002.png", "x");  // its right image is not there
  WriteFile(data / "image_02/data/0000000003.png", "x");
  fs::create_symlink(data / "image_03/data/nothing.png", data / "image_03/data/0000000003.png");
  const std::string split_path = (root / "split.txt").string();
  WriteFile(split_path,
            "2011_09_26/2011_09_26_drive_0001_sync 1 l\n"  // a folder, not an image
            "2011_09_26/2011_09_26_drive_0001_sync 2 l\n"  // other view missing
            "2011_09_26/2011_09_26_drive_0001_sync 2 r\n"  // own image missing
            "2011_09_26/2011_09_26_drive_0001_sync 3 l\n"  // a dangling link: not missing
            "2011_09_26/2011_09_26_drive_0009_sync 1 l\n"  // a drive not downloaded
            "no split line\n");
  const StereoManifest manifest = KittiRawManifest(root.string(), ReadSplitList(split_path));
  ASSERT_EQ(manifest.lines.size(), 6u);
  for (const ManifestLine& line : manifest.lines) EXPECT_FALSE(line.good()) << line.text;
  EXPECT_FALSE(ImagesMissing(manifest.lines[0])) << manifest.lines[0].error;
  EXPECT_TRUE(ImagesMissing(manifest.lines[1])) << manifest.lines[1].error;
  EXPECT_TRUE(ImagesMissing(manifest.lines[2])) << manifest.lines[2].error;
  EXPECT_FALSE(ImagesMissing(manifest.lines[3])) << manifest.lines[3].error;
  EXPECT_TRUE(ImagesMissing(manifest.lines[4])) << manifest.lines[4].error;
  EXPECT_FALSE(ImagesMissing(manifest.lines[5])) << manifest.lines[5].error;
}

}  // namespace
}  // namespace depth_hints
