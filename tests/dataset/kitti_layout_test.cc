#include "dataset/kitti_layout.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

void Touch(const fs::path& path) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << "x";
}

TEST(KittiLayout, FindsPngOrJpg) {
  const auto root = testing::MakeScratchDir("kitti_layout");
  Touch(root / "d/d_drive_0001_sync/image_02/data/0000000005.jpg");
  Touch(root / "d/d_drive_0001_sync/image_03/data/0000000005.png");
  EXPECT_EQ(*FindKittiImage(root.string(), "d/d_drive_0001_sync", 5, Side::kLeft),
            (root / "d/d_drive_0001_sync/image_02/data/0000000005.jpg").string());
  EXPECT_EQ(*FindKittiImage(root.string(), "d/d_drive_0001_sync", 5, Side::kRight),
            (root / "d/d_drive_0001_sync/image_03/data/0000000005.png").string());
  EXPECT_FALSE(FindKittiImage(root.string(), "d/d_drive_0001_sync", 6, Side::kLeft));
}

TEST(KittiLayout, ScanListsFramesWithBothCameras) {
  const auto root = testing::MakeScratchDir("kitti_scan");
  Touch(root / "d/d_drive_0001_sync/image_02/data/0000000001.png");
  Touch(root / "d/d_drive_0001_sync/image_03/data/0000000001.png");
  Touch(root / "d/d_drive_0001_sync/image_02/data/0000000002.png");  // no right image
  Touch(root / "d/d_drive_0001_sync/image_02/data/notes.txt");
  const std::vector<ImageId> images = ScanKittiRaw(root.string());
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[0], (ImageId{"d/d_drive_0001_sync", 1, Side::kLeft}));
  EXPECT_EQ(images[1], (ImageId{"d/d_drive_0001_sync", 1, Side::kRight}));
  EXPECT_THROW(ScanKittiRaw((root / "missing").string()), std::runtime_error);
}

// A file named with a frame number beyond int gets a message naming it, not a bare "stoi".
TEST(KittiLayout, AFrameNumberBeyondIntIsNamed) {
  const auto root = testing::MakeScratchDir("kitti_layout_big");
  const fs::path big = root / "d/d_drive_0001_sync/image_02/data/9999999999.png";
  Touch(big);
  try {
    ScanKittiRaw(root.string());
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(big.string() + ": frame number 9999999999 is beyond"),
              std::string::npos)
        << error.what();
  }
}

TEST(KittiLayout, ScansTheSharedKittiFrames) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const auto images = ScanKittiRaw((testing::SharedDir() / "data/kitti_raw").string());
  EXPECT_EQ(images.size(), 32u);
}

}  // namespace
}  // namespace depth_hints
