#include "dataset/calibration.h"

#include <gtest/gtest.h>

#include <fstream>

#include "test_support.h"

namespace depth_hints {
namespace {

using testing::MakeScratchDir;
using testing::SharedDir;

constexpr const char* kCamToCam =
    "calib_time: 09-Jan-2012 13:57:47\n"
    "S_rect_02: 1.242000e+03 3.750000e+02\n"
    "R_rect_00: 1 0 0 0 1 0 0 0 1\n"
    "P_rect_02: 700 0 600 35 0 700 180 0 0 0 1 0\n"
    "S_rect_03: 1.242000e+03 3.750000e+02\n"
    "P_rect_03: 700 0 600 -350 0 700 180 0 0 0 1 0\n";
constexpr const char* kVeloToCam =
    "calib_time: 15-Mar-2012 11:37:16\n"
    "R: 0 -1 0 0 0 -1 1 0 0\n"
    "T: 0 0 -0.25\n";

std::string WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

TEST(KittiCalibrationTest, ReadsTheSharedDrivesCalibration) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const KittiCalibration calibration = ReadKittiCalibrationOfSequence(
      (SharedDir() / "data/kitti_raw").string(), "2011_09_26/2011_09_26_drive_0001_sync");
  EXPECT_EQ(calibration.ImageSize(Side::kLeft), cv::Size(1242, 375));
  EXPECT_EQ(calibration.ImageSize(Side::kRight), cv::Size(1242, 375));
  EXPECT_DOUBLE_EQ(calibration.FocalLength(Side::kLeft), 721.5377);
  EXPECT_DOUBLE_EQ(calibration.Projection(Side::kRight)(0, 3), -339.5242);
  // (44.85728 + 339.5242) / 721.5377: the 0.533 m of KITTI's colour pair.
  EXPECT_NEAR(calibration.Baseline(), 0.532725, 1e-6);
  EXPECT_NEAR(calibration.FocalBaseline(Side::kLeft), 384.38148, 1e-4);
  EXPECT_DOUBLE_EQ(calibration.rectifying_rotation(0, 1), 9.837760e-03);
  EXPECT_DOUBLE_EQ(calibration.velodyne_translation[2], -2.717806e-01);
}

TEST(KittiCalibrationTest, ComposesProjectionRectificationAndVelodynePose) {
  const auto dir = MakeScratchDir("calibration");
  const KittiCalibration calibration = ReadKittiCalibration(
      WriteFile(dir / "cam.txt", kCamToCam), WriteFile(dir / "velo.txt", kVeloToCam));
  EXPECT_DOUBLE_EQ(calibration.Baseline(), 0.55);
  // A Velodyne point 10.25 m ahead, 1 m to the left, 0.5 m up: camera (-1, -0.5, 10).
  const cv::Vec3d image = calibration.VelodyneToImage(Side::kLeft) * cv::Vec4d(10.25, 1, 0.5, 1);
  EXPECT_DOUBLE_EQ(image[2], 10.0);
  EXPECT_DOUBLE_EQ(image[0] / image[2], 600.0 + (700.0 * -1.0 + 35.0) / 10.0);
  EXPECT_DOUBLE_EQ(image[1] / image[2], 180.0 + 700.0 * -0.5 / 10.0);
  const cv::Vec3d right = calibration.VelodyneToImage(Side::kRight) * cv::Vec4d(10.25, 1, 0.5, 1);
  EXPECT_DOUBLE_EQ(right[0] / right[2] - image[0] / image[2], -385.0 / 10.0);
}

TEST(KittiCalibrationTest, NamesTheFileAndTheKeyThatIsWrong) {
  const auto dir = MakeScratchDir("calibration_bad");
  const std::string velo = WriteFile(dir / "velo.txt", kVeloToCam);
  const auto expect_error = [&](const std::string& cam_text, const std::string& needle) {
    const std::string cam = WriteFile(dir / "cam.txt", cam_text);
    try {
      ReadKittiCalibration(cam, velo);
      ADD_FAILURE() << "no error for: " << needle;
    } catch (const CalibrationError& error) {
      EXPECT_NE(std::string(error.what()).find(cam), std::string::npos) << error.what();
      EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
    }
  };
  std::string missing = kCamToCam;
  missing.erase(missing.find("P_rect_03"));
  expect_error(missing, "no numeric value 'P_rect_03'");
  std::string short_row = kCamToCam;
  short_row.replace(short_row.find("0 0 1 0\nS_rect_03"), 8, "0 0 1\n");
  expect_error(short_row, "'P_rect_02' has 11 numbers, expected 12");
  std::string garbled = kCamToCam;
  garbled.replace(garbled.find("S_rect_02: 1.242000e+03"), 23, "S_rect_02: 1.242x00e+03");
  expect_error(garbled, "no numeric value 'S_rect_02'");
  // Found by the calibration fuzzer: a size beyond int's range must not be converted.
  for (const char* size : {"1.242000e+13", "-1.242e+03", "1242.5", "inf", "0"}) {
    std::string odd_size = kCamToCam;
    odd_size.replace(odd_size.find("S_rect_02: ") + 11, 12, size);
    expect_error(odd_size, "'S_rect_02' is not a positive image size");
  }
  std::string swapped = kCamToCam;
  swapped.replace(swapped.find(" 35 "), 4, " -400 ");
  expect_error(swapped, "camera 3 is not to the right of camera 2");
  EXPECT_THROW(ReadKittiCalibration((dir / "absent.txt").string(), velo), CalibrationError);
}

// Two values for one key: which one the other tool meant cannot be told, so neither is used.
TEST(KittiCalibrationTest, RefusesAKeyGivenTwiceNamingTheFileLineAndKey) {
  const auto dir = MakeScratchDir("calibration_twice");
  const std::string velo = WriteFile(dir / "velo.txt", kVeloToCam);
  const std::string cam = WriteFile(
      dir / "cam.txt", std::string(kCamToCam) + "P_rect_02: 710 0 600 35 0 710 180 0 0 0 1 0\n");
  try {
    ReadKittiCalibration(cam, velo);
    ADD_FAILURE() << "a repeated P_rect_02 was accepted";
  } catch (const CalibrationError& error) {
    EXPECT_NE(std::string(error.what())
                  .find(cam + ":7: key 'P_rect_02' is given again (first on "
                              "line 4)"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace depth_hints
