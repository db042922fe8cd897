// The kitti-2015 layout on the shared frames, and its bad trees.
#include "dataset/kitti_2015_layout.h"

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

TEST(Kitti2015Layout, OnTheSharedFrames) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path root = testing::SharedDir() / "data" / "kitti2015";
  const StereoManifest manifest = Kitti2015Manifest(root.string());
  EXPECT_TRUE(Errors(manifest).empty()) << Errors(manifest)[0];
  EXPECT_EQ(
      PairNames(manifest),
      (std::vector<std::string>{"training/000000_10", "training/000001_10", "training/000046_10"}));
  const ManifestPair& first = *manifest.lines[0].pair;
  EXPECT_EQ(first.left_path, Normal(root / "training/image_2/000000_10.png"));
  EXPECT_EQ(first.right_path, Normal(root / "training/image_3/000000_10.png"));
  EXPECT_FALSE(first.calibration) << "the shared frames come without calib_cam_to_cam";
  EXPECT_EQ(manifest.sha256.size(), 64u);
}

TEST(Kitti2015Layout, CalibrationMissingRightImageAndNotAKittiFolder) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path shared = testing::SharedDir() / "data" / "kitti2015" / "training";
  const fs::path root = testing::MakeScratchDir("manifest_kitti2015");
  for (const char* name : {"000000_10.png", "000001_10.png"}) {
    fs::create_directories(root / "training" / "image_2");
    fs::create_directories(root / "training" / "image_3");
    fs::copy_file(shared / "image_2" / name, root / "training" / "image_2" / name);
  }
  fs::copy_file(shared / "image_3" / "000001_10.png", root / "training/image_3/000001_10.png");
  // KITTI 2015's calibration files have the raw days' format: borrow 2011_09_26's.
  const fs::path day = testing::SharedDir() / "data" / "kitti_raw" / "2011_09_26";
  for (const char* kind : {"cam_to_cam", "velo_to_cam"}) {
    fs::create_directories(root / "training" / (std::string("calib_") + kind));
    fs::copy_file(day / (std::string("calib_") + kind + ".txt"),
                  root / "training" / (std::string("calib_") + kind) / "000001.txt");
  }
  const StereoManifest manifest = Kitti2015Manifest(root.string());
  EXPECT_EQ(PairNames(manifest), (std::vector<std::string>{"training/000001_10"}));
  const ManifestPair& calibrated = *manifest.lines[1].pair;
  ASSERT_TRUE(calibrated.calibration);
  EXPECT_DOUBLE_EQ(calibrated.calibration->fx, 721.5377);
  EXPECT_NEAR(calibrated.calibration->baseline, (44.85728 + 339.5242) / 721.5377, 1e-12);
  const std::vector<std::string> errors = Errors(manifest);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(
      errors[0].find("missing right image " + Normal(root / "training/image_3/000000_10.png")),
      std::string::npos)
      << errors[0];
  EXPECT_EQ(manifest.lines[0].text, "training/000000_10");

  const std::string message = ThrownMessage([&] { Kitti2015Manifest(shared.string()); });
  EXPECT_NE(message.find(shared.string() + " is not a KITTI 2015 folder"), std::string::npos)
      << message;
}

}  // namespace
}  // namespace depth_hints
