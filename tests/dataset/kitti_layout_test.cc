#include "dataset/kitti_layout.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "dataset/stereo_manifest.h"
#include "manifest_test_support.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

void Touch(const fs::path& path) { WriteFile(path, "x"); }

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

TEST(KittiRawManifest, FromASplitList) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path root = testing::SharedDir() / "data" / "kitti_raw";
  const fs::path dir = testing::MakeScratchDir("manifest_kitti_raw");
  const std::string split_path = (dir / "split.txt").string();
  WriteFile(split_path,
            "2011_09_26/2011_09_26_drive_0001_sync 0 r\n"
            "not a split line at all\n"
            "2011_09_26/2011_09_26_drive_0001_sync 999999 l\n"
            "2011_09_26/2011_09_26_drive_0001_sync 0000000000 l\n"
            "2011_09_26/2011_09_26_drive_0001_sync 999999 r\n");
  const StereoManifest manifest = KittiRawManifest(root.string(), ReadSplitList(split_path));
  ASSERT_EQ(manifest.lines.size(), 5u);
  EXPECT_EQ(manifest.sha256, ReadSplitList(split_path).sha256);

  const ManifestPair& right = *manifest.lines[0].pair;
  EXPECT_EQ(right.sequence, "2011_09_26/2011_09_26_drive_0001_sync");
  EXPECT_EQ(right.frame, 0);
  EXPECT_EQ(right.only_side, Side::kRight);
  const fs::path drive = root / "2011_09_26" / "2011_09_26_drive_0001_sync";
  EXPECT_EQ(right.left_path, Normal(drive / "image_02/data/0000000000.png"));
  EXPECT_EQ(right.right_path, Normal(drive / "image_03/data/0000000000.png"));
  EXPECT_EQ(manifest.lines[3].pair->only_side, Side::kLeft);
  // 2011_09_26's colour pair: P_rect_02[0,0], (P_rect_02[0,3] - P_rect_03[0,3]) / fx.
  ASSERT_TRUE(right.calibration);
  EXPECT_DOUBLE_EQ(right.calibration->fx, 721.5377);
  EXPECT_NEAR(right.calibration->baseline, (44.85728 + 339.5242) / 721.5377, 1e-12);
  EXPECT_DOUBLE_EQ(right.calibration->doffs, 0.0);

  const std::vector<std::string> errors = Errors(manifest);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0].rfind(split_path + ": malformed split line 2", 0), 0u) << errors[0];
  EXPECT_EQ(errors[1].rfind(split_path + ":3: ", 0), 0u) << errors[1];
  EXPECT_NE(errors[1].find("missing image "), std::string::npos) << errors[1];
  EXPECT_NE(errors[1].find("image_02/data/0000999999.png (nor .jpg)"), std::string::npos)
      << errors[1];
  EXPECT_EQ(errors[1].find("other view"), std::string::npos) << errors[1];
  // An r line whose left file is missing says that it is the pair's other view that is missing.
  EXPECT_EQ(errors[2].rfind(split_path + ":5: ", 0), 0u) << errors[2];
  EXPECT_NE(errors[2].find("the other view of the pair (left camera) is needed: missing image "),
            std::string::npos)
      << errors[2];
  EXPECT_NE(errors[2].find("image_02/data/0000999999.png (nor .jpg)"), std::string::npos)
      << errors[2];
  ASSERT_TRUE(manifest.lines[2].pair) << "the split line names its image";
  EXPECT_EQ(manifest.lines[2].pair->frame, 999999);
  EXPECT_EQ(manifest.lines[2].pair->only_side, Side::kLeft);
  EXPECT_FALSE(manifest.lines[1].pair);
  EXPECT_EQ(manifest.lines[1].text, "not a split line at all");
}

TEST(FindKittiImageFile, ANameTakenByAFolderOrADeadLinkIsSaidSoNotCalledMissing) {
  const fs::path root = testing::MakeScratchDir("taken_image_names");
  const std::string sequence = "2011_09_26/2011_09_26_drive_0001_sync";
  const fs::path data = root / sequence / "image_02" / "data";
  fs::create_directories(data / "0000000000.png");
  fs::create_symlink(data / "nowhere.jpg", data / "0000000001.jpg");
  for (const ImageExtension extension : {ImageExtension::kAuto, ImageExtension::kPng}) {
    const FoundImage folder =
        FindKittiImageFile(root.string(), sequence, 0, Side::kLeft, extension);
    EXPECT_FALSE(folder.path);
    EXPECT_NE(folder.error.find("0000000000.png is a folder, not an image file"), std::string::npos)
        << folder.error;
    EXPECT_EQ(folder.error.find("missing"), std::string::npos) << folder.error;
  }
  const FoundImage link =
      FindKittiImageFile(root.string(), sequence, 1, Side::kLeft, ImageExtension::kJpg);
  EXPECT_FALSE(link.path);
  EXPECT_NE(link.error.find("0000000001.jpg is a link to nothing"), std::string::npos)
      << link.error;
  const FoundImage absent =
      FindKittiImageFile(root.string(), sequence, 2, Side::kLeft, ImageExtension::kAuto);
  EXPECT_NE(absent.error.find("missing image"), std::string::npos) << absent.error;
}

TEST(KittiRawManifest, FindsEveryImageOfTheSharedTree) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const std::string root = (testing::SharedDir() / "data" / "kitti_raw").string();
  const std::string split = (testing::MakeScratchDir("manifest_kitti_all") / "all.txt").string();
  WriteSplitList(split, ScanKittiRaw(root));
  const StereoManifest manifest = KittiRawManifest(root, ReadSplitList(split));
  EXPECT_EQ(manifest.lines.size(), 32u);
  EXPECT_TRUE(Errors(manifest).empty()) << Errors(manifest)[0];
}

// A one-frame KITTI raw tree of copies of the shared frame 0 of drive 0001, with the listed
// calibration files of the shared day.
fs::path OneFrameKittiRaw(const std::string& name, std::vector<std::string> calibration_files) {
  const fs::path shared = testing::SharedDir() / "data" / "kitti_raw" / "2011_09_26";
  const fs::path root = testing::MakeScratchDir(name);
  for (const char* camera : {"image_02", "image_03"}) {
    const fs::path image = fs::path("2011_09_26_drive_0001_sync") / camera / "data/0000000000.png";
    fs::create_directories((root / "2011_09_26" / image).parent_path());
    fs::copy_file(shared / image, root / "2011_09_26" / image);
  }
  for (const std::string& file : calibration_files) {
    fs::copy_file(shared / file, root / "2011_09_26" / file);
  }
  return root;
}

TEST(KittiRawManifest, CalibrationAbsentOrBroken) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const std::string line = "2011_09_26/2011_09_26_drive_0001_sync 0 l\n";
  const fs::path cam_only = OneFrameKittiRaw("manifest_raw_cam_only", {"calib_cam_to_cam.txt"});
  WriteFile(cam_only / "split.txt", line);
  const StereoManifest uncalibrated =
      KittiRawManifest(cam_only.string(), ReadSplitList((cam_only / "split.txt").string()));
  ASSERT_TRUE(Errors(uncalibrated).empty()) << Errors(uncalibrated)[0];
  EXPECT_FALSE(uncalibrated.lines[0].pair->calibration);

  const fs::path broken = OneFrameKittiRaw("manifest_raw_broken", {"calib_velo_to_cam.txt"});
  WriteFile(broken / "2011_09_26" / "calib_cam_to_cam.txt", "P_rect_02: 1 2 3\n");
  WriteFile(broken / "split.txt", line + line);
  const StereoManifest manifest =
      KittiRawManifest(broken.string(), ReadSplitList((broken / "split.txt").string()));
  const std::vector<std::string> errors = Errors(manifest);
  ASSERT_EQ(errors.size(), 2u);  // the broken calibration, then the repeated line
  EXPECT_EQ(errors[0].rfind((broken / "split.txt").string() + ":1: ", 0), 0u) << errors[0];
  EXPECT_NE(errors[0].find((broken / "2011_09_26" / "calib_cam_to_cam.txt").string() +
                           ": 'P_rect_02' has 3 numbers"),
            std::string::npos)
      << errors[0];
  EXPECT_NE(errors[1].find("same image as line 1"), std::string::npos) << errors[1];
}

}  // namespace
}  // namespace depth_hints
