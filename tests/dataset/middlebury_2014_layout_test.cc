// The middlebury-2014 layout on the shared scenes, and its bad calibration.
#include "dataset/middlebury_2014_layout.h"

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

TEST(Middlebury2014Layout, OnTheSharedScenes) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path root = testing::SharedDir() / "data" / "middlebury";
  const StereoManifest manifest = Middlebury2014Manifest(root.string());
  // The 2005/2006 scenes (view1/view5, no calib.txt) are not 2014 scenes.
  EXPECT_EQ(PairNames(manifest), (std::vector<std::string>{"2014-MiddEval3-trainingQ/Motorcycle"}));
  EXPECT_TRUE(Errors(manifest).empty());
  const ManifestPair& motorcycle = *manifest.lines[0].pair;
  EXPECT_EQ(motorcycle.left_path, Normal(root / "2014-MiddEval3-trainingQ/Motorcycle/im0.png"));
  EXPECT_EQ(motorcycle.right_path, Normal(root / "2014-MiddEval3-trainingQ/Motorcycle/im1.png"));
  ASSERT_TRUE(motorcycle.calibration);
  EXPECT_DOUBLE_EQ(motorcycle.calibration->fx, 999.421);
  EXPECT_DOUBLE_EQ(motorcycle.calibration->baseline, 0.193001);
  EXPECT_DOUBLE_EQ(motorcycle.calibration->doffs, 32.778);

  // A root with a trailing slash, and a scene folder as the root (named after itself).
  EXPECT_EQ(PairNames(Middlebury2014Manifest(root.string() + "/")), PairNames(manifest));
  const fs::path scene = root / "2014-MiddEval3-trainingQ" / "Motorcycle";
  for (const std::string& scene_root : {scene.string(), scene.string() + "/"}) {
    const StereoManifest one = Middlebury2014Manifest(scene_root);
    EXPECT_EQ(PairNames(one), (std::vector<std::string>{"Motorcycle"})) << scene_root;
    EXPECT_EQ(one.lines[0].pair->left_path, motorcycle.left_path);
  }
}

TEST(Middlebury2014Layout, BadOrMissingCalibration) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path shared =
      testing::SharedDir() / "data" / "middlebury" / "2014-MiddEval3-trainingQ" / "Motorcycle";
  const fs::path root = testing::MakeScratchDir("manifest_middlebury");
  for (const char* scene : {"broken", "uncalibrated"}) {
    fs::create_directories(root / scene);
    fs::copy_file(shared / "im0.png", root / scene / "im0.png");
    fs::copy_file(shared / "im1.png", root / scene / "im1.png");
  }
  WriteFile(root / "broken" / "calib.txt",
            "cam0=[999.421 0 294.182; 0 999.421 252.932; 0 0 1]\n"
            "doffs=32.778\nbaseline=about 19 cm\n");
  const StereoManifest manifest = Middlebury2014Manifest(root.string());
  EXPECT_EQ(PairNames(manifest), (std::vector<std::string>{"uncalibrated"}));
  EXPECT_FALSE(manifest.lines[1].pair->calibration);
  const std::vector<std::string> errors = Errors(manifest);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find((root / "broken" / "calib.txt").string() +
                           ": baseline 'about 19 cm' is not a number"),
            std::string::npos)
      << errors[0];

  const std::string empty = testing::MakeScratchDir("manifest_middlebury_empty").string();
  EXPECT_NE(ThrownMessage([&] { Middlebury2014Manifest(empty); }).find("holds no Middlebury"),
            std::string::npos);
}

}  // namespace
}  // namespace depth_hints
