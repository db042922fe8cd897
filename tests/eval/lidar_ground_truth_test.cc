#include "eval/lidar_ground_truth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

#include "eval/disparity_ground_truth.h"
#include "eval/ground_truth_error.h"
#include "test_support.h"

namespace depth_hints {
namespace {

using testing::MakeScratchDir;
using testing::SharedDir;

// fx = fy = 128, principal point (0, 0), camera 2 at the rectified origin; the Velodyne sits at
// the camera (T = 0) looking along its z: camera (X, Y, Z) = (-y, -z, x).
KittiCalibration SimpleCalibration(double projected_depth_offset = 0.0) {
  KittiCalibration calibration;
  const cv::Matx34d left(128, 0, 0, 0, 0, 128, 0, 0, 0, 0, 1, projected_depth_offset);
  cv::Matx34d right = left;
  right(0, 3) = -64;
  calibration.rectified_projection = {left, right};
  calibration.rectified_size = {cv::Size(8, 6), cv::Size(8, 6)};
  calibration.rectifying_rotation = cv::Matx33d::eye();
  calibration.velodyne_rotation = cv::Matx33d(0, -1, 0, 0, 0, -1, 1, 0, 0);
  calibration.velodyne_translation = cv::Vec3d(0, 0, 0);
  return calibration;
}

// The Velodyne point at depth `x` that camera 2 sees at (u, v).
cv::Vec4f PointAt(double u, double v, float x) {
  return cv::Vec4f(x, static_cast<float>(-u * x / 128.0), static_cast<float>(-v * x / 128.0), 0.f);
}

cv::Mat Scan(const std::vector<cv::Vec4f>& points) {
  return cv::Mat(points, true).reshape(4, static_cast<int>(points.size()));
}

TEST(LidarGroundTruthTest, EigenProtocolPixelsDepthAndNearestPoint) {
  const std::vector<cv::Vec4f> points = {
      PointAt(3, 2, 10.f),    // pixel (2, 1)
      PointAt(3, 2, 4.f),     // same pixel, nearer: wins
      PointAt(3, 2, 12.f),    // same pixel, farther
      PointAt(2.5, 4, 16.f),  // u = 2.5 rounds to even 2: pixel (1, 3)
      PointAt(3.5, 4, 16.f),  // u = 3.5 rounds to even 4: pixel (3, 3)
      PointAt(0.4, 1, 5.f),   // round(u) - 1 = -1: outside
      PointAt(8.4, 1, 5.f),   // round(u) - 1 = 7 = W - 1: inside
      // Behind the Velodyne (x < 0), yet projecting onto pixel (2, 1) with depth -6: dropped.
      cv::Vec4f(-6.f, 0.140625f, 0.09375f, 0.f),
  };
  const cv::Mat depth = ProjectVelodyneScan(Scan(points), SimpleCalibration(), Side::kLeft, {8, 6});
  ASSERT_EQ(depth.type(), CV_32FC1);
  EXPECT_EQ(depth.at<float>(1, 2), 4.f);
  EXPECT_EQ(depth.at<float>(3, 1), 16.f);
  EXPECT_EQ(depth.at<float>(3, 3), 16.f);
  EXPECT_EQ(depth.at<float>(0, 7), 5.f);
  EXPECT_EQ(cv::countNonZero(depth), 4);
}

TEST(LidarGroundTruthTest, DepthCompletionConventionsUseCameraDepthAndNoOffset) {
  const std::vector<cv::Vec4f> points = {PointAt(3, 2, 10.f), PointAt(8.4, 1, 5.f)};
  const cv::Mat depth = ProjectVelodyneScan(Scan(points), SimpleCalibration(0.25), Side::kLeft,
                                            {8, 6}, LidarProjection::KittiDepthCompletion());
  // u, v are divided by the projected depth x + 0.25, which is the depth.
  EXPECT_FLOAT_EQ(depth.at<float>(2, 3), 10.25f);
  EXPECT_EQ(cv::countNonZero(depth), 1);  // round(8.4 * 5 / 5.25) = 8 = W: outside
}

TEST(LidarGroundTruthTest, RightCameraUsesItsProjection) {
  // Camera 3 is 0.5 m to the right: u shifts by -64 / x.
  const cv::Mat depth =
      ProjectVelodyneScan(Scan({PointAt(6, 2, 16.f)}), SimpleCalibration(), Side::kRight, {8, 6});
  EXPECT_EQ(depth.at<float>(1, 1), 16.f);  // u = 6 - 4 = 2
}

TEST(LidarGroundTruthTest, ReadsScansAndRejectsBrokenFiles) {
  const auto dir = MakeScratchDir("velodyne");
  const std::vector<float> values = {1.f, 2.f, 3.f, 0.5f, -4.f, 5.f, 6.f, 0.25f};
  std::ofstream(dir / "scan.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
  const cv::Mat scan = ReadVelodyneScan((dir / "scan.bin").string());
  ASSERT_EQ(scan.rows, 2);
  EXPECT_EQ(scan.at<cv::Vec4f>(1), cv::Vec4f(-4.f, 5.f, 6.f, 0.25f));

  std::ofstream(dir / "short.bin", std::ios::binary).write("0123456789abcdefX", 17);
  std::ofstream(dir / "empty.bin", std::ios::binary);
  for (const char* name : {"short.bin", "empty.bin", "absent.bin"}) {
    const std::string path = (dir / name).string();
    try {
      ReadVelodyneScan(path);
      ADD_FAILURE() << name << " was read";
    } catch (const GroundTruthError& error) {
      EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
    }
  }
}

// The point count comes from the file size: a file of more points than any scanner makes is
// refused before its points are allocated.
TEST(LidarGroundTruthTest, AScanOfMorePointsThanTheCapIsRefusedUnread) {
  const auto dir = MakeScratchDir("velodyne_huge");
  const std::string path = (dir / "huge.bin").string();
  std::ofstream(path, std::ios::binary);
  std::filesystem::resize_file(path, (kMaxVelodynePoints + 1) * 16);  // sparse: no disk used
  try {
    ReadVelodyneScan(path);
    ADD_FAILURE() << "a scan of " << kMaxVelodynePoints + 1 << " points was read";
  } catch (const GroundTruthError& error) {
    EXPECT_NE(std::string(error.what())
                  .find(path + ": not a Velodyne scan: 16000016 bytes hold "
                               "1000001 points, at most 1000000 are read"),
              std::string::npos)
        << error.what();
  }
}

TEST(LidarGroundTruthTest, NoScanMeansNoGroundTruth) {
  const auto dir = MakeScratchDir("velodyne_root");
  const ImageId id{"2011_09_26/2011_09_26_drive_0001_sync", 7, Side::kLeft};
  EXPECT_EQ(VelodyneScanPath(dir.string(), id),
            dir.string() +
                "/2011_09_26/2011_09_26_drive_0001_sync/velodyne_points/data/"
                "0000000007.bin");
  EXPECT_FALSE(LoadLidarGroundTruth(dir.string(), id, SimpleCalibration()));
}

// Agreement of a projection with KITTI depth completion's velodyne_raw map of the same scan, on
// the pixels both have.
struct Agreement {
  int both = 0;
  double within_5_percent = 0.0;  // share with |difference| < 5% of the map's depth
  double median_abs_difference = 0.0;
};

Agreement Compare(const cv::Mat& projected, const cv::Mat& kitti) {
  std::vector<double> differences;
  int within = 0;
  for (int y = 0; y < kitti.rows; ++y) {
    for (int x = 0; x < kitti.cols; ++x) {
      const float a = projected.at<float>(y, x), b = kitti.at<float>(y, x);
      if (a <= 0.f || b <= 0.f) continue;
      differences.push_back(std::abs(a - b));
      within += differences.back() < 0.05 * b;
    }
  }
  Agreement agreement;
  agreement.both = static_cast<int>(differences.size());
  if (differences.empty()) return agreement;
  agreement.within_5_percent = static_cast<double>(within) / differences.size();
  std::nth_element(differences.begin(), differences.begin() + differences.size() / 2,
                   differences.end());
  agreement.median_abs_difference = differences[differences.size() / 2];
  return agreement;
}

class SharedLidarTest : public ::testing::Test {
 protected:
  void SetUp() override {
    DEPTH_HINTS_REQUIRE_SHARED();
    root_ = (SharedDir() / "data/kitti_raw").string();
    calibration_ = ReadKittiCalibrationOfSequence(root_, kSequence);
  }

  cv::Mat Project(int frame, Side side, const LidarProjection& projection) const {
    const ImageId id{kSequence, frame, side};
    return ProjectVelodyneScan(ReadVelodyneScan(VelodyneScanPath(root_, id)), calibration_, side,
                               calibration_.ImageSize(side), projection);
  }

  static cv::Mat VelodyneRaw(Side side) {
    return ReadKitti16BitPng((SharedDir() /
                              "data/kitti_depth/2011_09_26_drive_0001_sync/"
                              "proj_depth/velodyne_raw" /
                              CameraFolder(side) / "0000000005.png")
                                 .string());
  }

  static constexpr const char* kSequence = "2011_09_26/2011_09_26_drive_0001_sync";
  std::string root_;
  KittiCalibration calibration_;
};

// velodyne_raw is KITTI's own projection of scan 5. With its conventions (no -1 after rounding,
// the camera's z as depth) a third of its ~19,000 pixels coincide with ours, and there the depths
// agree to a few centimetres: measured 6,239 / 6,306 pixels (image_02 / image_03), 99.4 / 99.5%
// within 5%, median |difference| 0.033 m. The rest land one pixel over: KITTI's points are
// shifted by a fraction of a pixel that varies across the image (and their depth by -8 cm on the
// left to +6 cm on the right), as from its ego-motion correction of the rotating scan.
TEST_F(SharedLidarTest, AgreesWithKittiDepthCompletionVelodyneRaw) {
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const cv::Mat kitti = VelodyneRaw(side);
    ASSERT_EQ(kitti.size(), cv::Size(1242, 375));
    const cv::Mat ours = Project(5, side, LidarProjection::KittiDepthCompletion());
    const int ours_pixels = cv::countNonZero(ours), kitti_pixels = cv::countNonZero(kitti);
    EXPECT_NEAR(ours_pixels, kitti_pixels, 0.01 * kitti_pixels);  // 19,137 vs 19,154 (image_02)
    const Agreement agreement = Compare(ours, kitti);
    SCOPED_TRACE(CameraFolder(side));
    std::printf(
        "velodyne_raw %s frame 5: %d of %d pixels coincide, %.2f%% within 5%%, median "
        "|difference| %.3f m\n",
        CameraFolder(side).c_str(), agreement.both, kitti_pixels,
        100.0 * agreement.within_5_percent, agreement.median_abs_difference);
    EXPECT_GT(agreement.both, 0.30 * kitti_pixels);
    EXPECT_GT(agreement.within_5_percent, 0.98);
    EXPECT_LT(agreement.median_abs_difference, 0.05);

    // The neighbouring scans agree far worse (measured: 2,755-3,842 coinciding pixels, median
    // |difference| 0.26-0.35 m): velodyne_raw is of frame 5, and so is our projection of scan 5.
    for (const int other : {3, 4}) {
      const Agreement neighbour =
          Compare(Project(other, side, LidarProjection::KittiDepthCompletion()), kitti);
      EXPECT_LT(neighbour.both, 0.7 * agreement.both) << "frame " << other;
      EXPECT_GT(neighbour.median_abs_difference, 5 * agreement.median_abs_difference)
          << "frame " << other;
    }
  }
}

// The Eigen protocol moves every point one pixel up and left of KITTI's convention (its "- 1"
// copies 1-based MATLAB indexing) and measures depth from the LiDAR (x), 0.27 m behind camera 0:
// few pixels coincide with velodyne_raw (measured 1,305 of 19,154) and those differ by about that
// lever arm (median 0.24 m).
TEST_F(SharedLidarTest, EigenProtocolIsKittisProjectionShiftedByOnePixelAndMeasuredFromTheLidar) {
  const cv::Mat kitti = VelodyneRaw(Side::kLeft);
  const cv::Mat eigen = Project(5, Side::kLeft, LidarProjection::Eigen());
  const Agreement agreement = Compare(eigen, kitti);
  EXPECT_LT(agreement.both, 0.1 * cv::countNonZero(kitti));
  EXPECT_GT(agreement.median_abs_difference, 0.15);
  EXPECT_LT(agreement.median_abs_difference, 0.35);

  // Shifted back by one pixel, the Eigen map has exactly the pixels of the depth-completion
  // projection (inside the image less the first row and column), each about 0.27 m deeper.
  const cv::Mat completion = Project(5, Side::kLeft, LidarProjection::KittiDepthCompletion());
  const cv::Rect interior(1, 1, eigen.cols - 1, eigen.rows - 1);
  const cv::Mat eigen_shifted = eigen(cv::Rect(0, 0, eigen.cols - 1, eigen.rows - 1));
  EXPECT_EQ(cv::countNonZero((eigen_shifted > 0) != (completion(interior) > 0)), 0);
  std::vector<float> lever;
  for (int y = 0; y < eigen_shifted.rows; ++y) {
    for (int x = 0; x < eigen_shifted.cols; ++x) {
      const float z = completion(interior).at<float>(y, x);
      if (z > 0.f) lever.push_back(eigen_shifted.at<float>(y, x) - z);
    }
  }
  std::nth_element(lever.begin(), lever.begin() + lever.size() / 2, lever.end());
  // -T_z = 0.272 m, less P_rect_02[2,3], plus ~2 cm from the LiDAR's 0.85 degree pitch on points
  // below it: measured 0.287.
  EXPECT_GT(lever[lever.size() / 2], 0.25);
  EXPECT_LT(lever[lever.size() / 2], 0.31);
}

TEST_F(SharedLidarTest, GroundTruthOfAFrameWithAScan) {
  const std::optional<LidarGroundTruth> truth =
      LoadLidarGroundTruth(root_, {kSequence, 5, Side::kRight}, calibration_);
  ASSERT_TRUE(truth);
  EXPECT_EQ(truth->depth.size(), cv::Size(1242, 375));
  EXPECT_NEAR(truth->focal_baseline, 721.5377 * 0.532725, 1e-3);
  double min = 0, max = 0;
  cv::minMaxLoc(truth->depth, &min, &max);
  EXPECT_EQ(min, 0.0);
  EXPECT_GT(max, 50.0);
  EXPECT_GT(cv::countNonZero(truth->depth), 18000);
}

}  // namespace
}  // namespace depth_hints
