#include "pipeline/extra_candidate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "image/disparity_file.h"
#include "image/image_io.h"
#include "image/stereo_pair.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

void WriteFile(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string FloatBytes(const cv::Mat& values, bool bottom_up) {
  std::string bytes;
  for (int i = 0; i < values.rows; ++i) {
    const int row = bottom_up ? values.rows - 1 - i : i;
    bytes.append(reinterpret_cast<const char*>(values.ptr<float>(row)),
                 sizeof(float) * static_cast<size_t>(values.cols));
  }
  return bytes;
}

// A little-endian one-channel PFM of `values` (rows bottom to top, as the format stores them).
std::string Pfm(const cv::Mat& values) {
  return "Pf\n" + std::to_string(values.cols) + " " + std::to_string(values.rows) + "\n-1\n" +
         FloatBytes(values, true);
}

// A float32 .npy 1.0 of shape (H, W).
std::string Npy(const cv::Mat& values) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" +
                       std::to_string(values.rows) + ", " + std::to_string(values.cols) + "), }";
  header.append(63 - (10 + header.size()) % 64, ' ');
  header += '\n';
  return std::string("\x93NUMPY\x01\x00", 8) + static_cast<char>(header.size() & 0xff) +
         static_cast<char>(header.size() >> 8) + header + FloatBytes(values, false);
}

std::string ErrorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const std::exception& error) {
    return error.what();
  }
  ADD_FAILURE() << "nothing thrown";
  return "";
}

// The same map as a KITTI PNG, a .npy and a .pfm reads as the same disparity; what is not
// positive and finite is no disparity.
TEST(DisparityFile, PngNpyAndPfmReadAsTheSameDisparity) {
  const fs::path dir = testing::MakeScratchDir("disparity_files");
  cv::Mat values(3, 4, CV_32FC1);
  for (int i = 0; i < 12; ++i) values.at<float>(i / 4, i % 4) = 0.25f * static_cast<float>(i * 7);
  cv::Mat kitti;
  values.convertTo(kitti, CV_16U, 256.0);
  ASSERT_TRUE(cv::imwrite((dir / "d.png").string(), kitti));
  WriteFile(dir / "d.npy", Npy(values));
  WriteFile(dir / "d.pfm", Pfm(values));
  for (const char* extension : kDisparityFileExtensions) {
    const cv::Mat read = ReadDisparityFile((dir / (std::string("d") + extension)).string());
    EXPECT_EQ(cv::norm(read, values, cv::NORM_INF), 0.0) << extension;
  }
  cv::Mat odd = values.clone();
  odd.at<float>(0, 1) = -3.f;
  odd.at<float>(1, 1) = std::numeric_limits<float>::infinity();
  odd.at<float>(2, 1) = std::numeric_limits<float>::quiet_NaN();
  WriteFile(dir / "odd.npy", Npy(odd));
  const cv::Mat read = ReadDisparityFile((dir / "odd.npy").string());
  for (int y = 0; y < 3; ++y) EXPECT_EQ(read.at<float>(y, 1), 0.f) << y;
}

// A header declaring more than the image limits, or more than the file holds, is refused before
// anything of that size is allocated, naming the file.
TEST(DisparityFile, DeclaredSizesAreBoundedBeforeAllocation) {
  const fs::path dir = testing::MakeScratchDir("disparity_bombs");
  const fs::path huge = dir / "huge.pfm";
  WriteFile(huge, "Pf\n100000 100000\n-1\nxxxx");
  std::string message = ErrorOf([&] { ReadDisparityFile(huge.string()); });
  EXPECT_NE(message.find(huge.string() + ": the PFM header declares 100000x100000"),
            std::string::npos)
      << message;
  const fs::path short_file = dir / "short.pfm";
  WriteFile(short_file, "Pf\n4000 4000\n-1\nxxxx");
  message = ErrorOf([&] { ReadDisparityFile(short_file.string()); });
  EXPECT_NE(message.find(short_file.string() + ": truncated PFM"), std::string::npos) << message;
  const fs::path eight_bit = dir / "eight.png";
  ASSERT_TRUE(cv::imwrite(eight_bit.string(), cv::Mat(2, 2, CV_8UC1, cv::Scalar(9))));
  message = ErrorOf([&] { ReadDisparityFile(eight_bit.string()); });
  EXPECT_NE(message.find("must be a 16-bit one-channel PNG"), std::string::npos) << message;
}

// A map of another size is resized with nearest neighbour and its values scaled to the hint
// width, in 1/16 px; one the hint cannot hold is refused, naming the file.
TEST(ExtraCandidate, ScalesToTheHintSizeInSixteenthsOfAPixel) {
  const fs::path dir = testing::MakeScratchDir("extra_candidate_scale");
  cv::Mat values(4, 8, CV_32FC1, cv::Scalar(10.f));
  values.at<float>(0, 0) = 0.f;
  WriteFile(dir / "d.pfm", Pfm(values));
  const cv::Mat raw = ExtraCandidateDisparity((dir / "d.pfm").string(), {4, 2});
  ASSERT_EQ(raw.type(), CV_16SC1);
  ASSERT_EQ(raw.size(), cv::Size(4, 2));
  EXPECT_EQ(raw.at<int16_t>(0, 0), 0);
  EXPECT_EQ(raw.at<int16_t>(1, 3), 5 * 16);
  values.at<float>(3, 7) = 5000.f;
  WriteFile(dir / "far.pfm", Pfm(values));
  const std::string message = ErrorOf([&] {
    ExtraCandidateDisparity((dir / "far.pfm").string(), {8, 4});
  });
  EXPECT_NE(message.find((dir / "far.pfm").string() + ": disparity 5000 px"), std::string::npos)
      << message;
}

TEST(ExtraCandidate, ItsFileIsTheOneMapOfTheImage) {
  const fs::path dir = testing::MakeScratchDir("extra_candidate_path");
  const ImageId id{"2011_09_26/drive", 5, Side::kRight};
  const fs::path stem = dir / "2011_09_26/drive/image_03/0000000005";
  std::string message = ErrorOf([&] { ExtraCandidatePath(dir.string(), id); });
  EXPECT_NE(message.find("missing extra candidate " + stem.string() + ".png (nor .npy, .pfm)"),
            std::string::npos)
      << message;
  WriteFile(stem.string() + ".npy", "x");
  EXPECT_EQ(ExtraCandidatePath(dir.string(), id), stem.string() + ".npy");
  WriteFile(stem.string() + ".pfm", "x");
  message = ErrorOf([&] { ExtraCandidatePath(dir.string(), id); });
  EXPECT_NE(message.find(stem.string() + ".npy and " + stem.string() + ".pfm are both there"),
            std::string::npos)
      << message;
}

}  // namespace
}  // namespace depth_hints
