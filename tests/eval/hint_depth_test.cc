// ReadReferenceHint: the reference's .npy hints, and .npy files whose header promises more than
// the file holds.
#include "eval/hint_depth.h"

#include <gtest/gtest.h>

#include <fstream>

#include "eval/ground_truth_error.h"
#include "store/npy_export.h"
#include "test_support.h"

namespace depth_hints {
namespace {

// A version 1.0 .npy of float32 with `shape` in its header and `data_bytes` zero bytes after it.
std::string WriteNpy(const std::filesystem::path& path, const std::string& shape,
                     size_t data_bytes) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + ", }";
  header.resize(((10 + header.size() + 1 + 63) / 64) * 64 - 10 - 1, ' ');
  header += '\n';
  std::ofstream file(path, std::ios::binary);
  file.write("\x93NUMPY\x01\x00", 8);
  const char length[2] = {static_cast<char>(header.size() & 0xff),
                          static_cast<char>(header.size() >> 8)};
  file.write(length, 2);
  file << header << std::string(data_bytes, '\0');
  return path.string();
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadReferenceHint(path);
  } catch (const GroundTruthError& error) {
    return error.what();
  }
  return "(read)";
}

TEST(ReadReferenceHintTest, ReadsWhatExportWrites) {
  const auto dir = testing::MakeScratchDir("reference_hint");
  const std::string path = (dir / "hint.npy").string();
  WriteNpyDepth(path, cv::Mat(5, 7, CV_32FC1, cv::Scalar(2.5f)));
  const cv::Mat hint = ReadReferenceHint(path);
  ASSERT_EQ(hint.size(), cv::Size(7, 5));
  EXPECT_EQ(hint.at<float>(4, 6), 2.5f);
  EXPECT_EQ(ReadReferenceHint(WriteNpy(dir / "plain.npy", "(5, 7)", 5 * 7 * 4)).size(),
            cv::Size(7, 5));
}

// A 193-byte file declaring 20000 x 40000 pixels asked for 3.2 GB before it was found short.
TEST(ReadReferenceHintTest, ADeclaredShapeIsCheckedBeforeAnythingIsAllocated) {
  const auto dir = testing::MakeScratchDir("reference_hint_bomb");
  const std::string huge = WriteNpy(dir / "huge.npy", "(1, 20000, 40000)", 65);
  EXPECT_NE(ErrorOf(huge).find(huge + ": the .npy header declares 40000x20000 pixels; at most "
                                      "20000 px a side"),
            std::string::npos)
      << ErrorOf(huge);
  const std::string short_data = WriteNpy(dir / "short.npy", "(1, 4000, 4000)", 65);
  EXPECT_NE(ErrorOf(short_data)
                .find(short_data + ": the .npy header declares 4000x4000 float32 pixels (64000000 "
                                   "bytes), the file holds 65 bytes of data"),
            std::string::npos)
      << ErrorOf(short_data);
  const std::string three = WriteNpy(dir / "three.npy", "(2, 5, 7)", 2 * 5 * 7 * 4);
  EXPECT_NE(ErrorOf(three).find("has shape (1, H, W) or (H, W), this has (2, 5, 7)"),
            std::string::npos)
      << ErrorOf(three);
}

}  // namespace
}  // namespace depth_hints
