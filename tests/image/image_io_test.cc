// ReadRgbImage's errors and WriteRgbPng; decoding against Pillow is in pillow_reference_test.cc.
#include "image/image_io.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;
using testing::MakeScratchDir;

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// A smooth colour image, so that its JPEG is like a photograph's.
cv::Mat Gradient(cv::Size size) {
  cv::Mat image(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      image.at<cv::Vec3b>(y, x) = cv::Vec3b(x % 256, y % 256, (x + 2 * y) % 256);
    }
  }
  return image;
}

std::string EncodeJpeg(const cv::Mat& rgb) {
  std::vector<uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(".jpg", rgb, bytes, {cv::IMWRITE_JPEG_QUALITY, 92}));
  return std::string(bytes.begin(), bytes.end());
}

// ReadRgbImage(path) throws ImageError whose message names the path and contains `problem`.
void ExpectReadError(const fs::path& path, const std::string& problem) {
  try {
    ReadRgbImage(path.string());
    ADD_FAILURE() << path << ": expected ImageError containing \"" << problem << "\"";
  } catch (const ImageError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find(problem), std::string::npos) << message;
  }
}

TEST(ReadRgbImageTest, MissingFile) {
  ExpectReadError(MakeScratchDir("io_missing") / "nothing_here.png", "no such file");
}

TEST(ReadRgbImageTest, DirectoryInsteadOfFile) {
  ExpectReadError(MakeScratchDir("io_directory"), "is a directory");
}

TEST(ReadRgbImageTest, EmptyFile) {
  const fs::path path = MakeScratchDir("io_empty") / "empty.png";
  WriteBytes(path, "");
  ExpectReadError(path, "empty");
}

TEST(ReadRgbImageTest, RandomBytes) {
  const fs::path path = MakeScratchDir("io_random") / "noise.png";
  cv::Mat noise(1, 4096, CV_8UC1);
  cv::RNG(3).fill(noise, cv::RNG::UNIFORM, 0, 256);
  WriteBytes(path, std::string(noise.ptr<char>(), noise.total()));
  ExpectReadError(path, "not a PNG or JPEG");
}

TEST(ReadRgbImageTest, UnreadableFile) {
  if (geteuid() == 0) {
    // Root reads files whatever their permissions: run this test again as nobody.
    std::string output;
    if (testing::RunShell("command -v setpriv", &output) != 0) {
      GTEST_SKIP() << "running as root, and setpriv is not there to drop privileges";
    }
    const std::string self = fs::read_symlink("/proc/self/exe").string();
    const int status =
        testing::RunShell("setpriv --reuid=65534 --regid=65534 --clear-groups '" + self +
                              "' --gtest_filter=ReadRgbImageTest.UnreadableFile",
                          &output);
    EXPECT_EQ(status, 0) << output;
    EXPECT_NE(output.find("[  PASSED  ] 1 test"), std::string::npos) << output;
    return;
  }
  const fs::path path = MakeScratchDir("io_unreadable") / "locked.png";
  WriteRgbPng(path.string(), Gradient({8, 8}));
  fs::permissions(path, fs::perms::none);
  ExpectReadError(path, "Permission denied");
}

TEST(ReadRgbImageTest, TruncatedPng) {
  const fs::path dir = MakeScratchDir("io_truncated_png");
  cv::Mat noise(100, 200, CV_8UC3);
  cv::RNG(5).fill(noise, cv::RNG::UNIFORM, 0, 256);
  WriteRgbPng((dir / "whole.png").string(), noise);
  const std::string whole = ReadBytes(dir / "whole.png");
  WriteBytes(dir / "half.png", whole.substr(0, whole.size() / 2));
  ExpectReadError(dir / "half.png", "truncated PNG");
  WriteBytes(dir / "no_iend.png", whole.substr(0, whole.size() - 12));
  ExpectReadError(dir / "no_iend.png", "truncated PNG");
}

TEST(ReadRgbImageTest, TruncatedJpeg) {
  const fs::path dir = MakeScratchDir("io_truncated_jpeg");
  const std::string whole = EncodeJpeg(Gradient({320, 240}));
  WriteBytes(dir / "half.jpg", whole.substr(0, whole.size() / 2));
  ExpectReadError(dir / "half.jpg", "truncated JPEG");
  WriteBytes(dir / "no_eoi.jpg", whole.substr(0, whole.size() - 2));
  ExpectReadError(dir / "no_eoi.jpg", "truncated JPEG");
}

// Cut inside its scan and closed with an end-of-image marker, the markers are whole: libjpeg
// made the rest of the image up as gray, with a warning that named no file.
TEST(ReadRgbImageTest, AJpegCutInsideItsScanAndClosedWithAnEndMarkerFails) {
  const fs::path dir = MakeScratchDir("io_jpeg_cut_scan");
  const std::string whole = EncodeJpeg(Gradient({320, 240}));
  WriteBytes(dir / "cut.jpg", whole.substr(0, whole.size() / 2) + "\xFF\xD9");
  ExpectReadError(dir / "cut.jpg",
                  "corrupt JPEG (Corrupt JPEG data: premature end of data segment)");
}

TEST(ReadRgbImageTest, TruncatedKittiFiles) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path dir = MakeScratchDir("io_truncated_kitti");
  const fs::path kitti = testing::SharedDir() / "data" / "kitti_raw" / "2011_09_26" /
                         "2011_09_26_drive_0001_sync" / "image_02" / "data" / "0000000000.png";
  const std::string png = ReadBytes(kitti);
  ASSERT_FALSE(png.empty()) << kitti;
  WriteBytes(dir / "half.png", png.substr(0, png.size() / 2));
  ExpectReadError(dir / "half.png", "truncated PNG");
  const std::string jpeg = EncodeJpeg(ReadRgbImage(kitti.string()));
  WriteBytes(dir / "half.jpg", jpeg.substr(0, jpeg.size() / 2));
  ExpectReadError(dir / "half.jpg", "truncated JPEG");
}

TEST(ReadRgbImageTest, JpegWithDataAfterTheEndIsRead) {
  const fs::path dir = MakeScratchDir("io_jpeg_trailer");
  const std::string whole = EncodeJpeg(Gradient({64, 48}));
  WriteBytes(dir / "whole.jpg", whole);
  WriteBytes(dir / "trailer.jpg", whole + std::string(100, '\0') + "trailing bytes");
  const cv::Mat expected = ReadRgbImage((dir / "whole.jpg").string());
  const cv::Mat actual = ReadRgbImage((dir / "trailer.jpg").string());
  EXPECT_EQ(cv::norm(actual, expected, cv::NORM_INF), 0);
}

TEST(ReadRgbImageTest, GrayscalePngComesBackAsThreeEqualChannels) {
  const fs::path path = MakeScratchDir("io_gray") / "gray.png";
  cv::Mat gray(30, 40, CV_8UC1);
  cv::RNG(9).fill(gray, cv::RNG::UNIFORM, 0, 256);
  ASSERT_TRUE(cv::imwrite(path.string(), gray));
  const cv::Mat rgb = ReadRgbImage(path.string());
  ASSERT_EQ(rgb.type(), CV_8UC3);
  std::vector<cv::Mat> channels;
  cv::split(rgb, channels);
  for (const cv::Mat& channel : channels) EXPECT_EQ(cv::norm(channel, gray, cv::NORM_INF), 0);
}

TEST(ReadRgbImageTest, SixteenBitPngIsRejected) {
  const fs::path dir = MakeScratchDir("io_16bit");
  ASSERT_TRUE(
      cv::imwrite((dir / "rgb16.png").string(), cv::Mat(5, 6, CV_16UC3, cv::Scalar::all(999))));
  ExpectReadError(dir / "rgb16.png", "16-bit PNG");
  ASSERT_TRUE(cv::imwrite((dir / "gray16.png").string(), cv::Mat(5, 6, CV_16UC1, cv::Scalar(999))));
  ExpectReadError(dir / "gray16.png", "16-bit PNG");
}

// Decompression bombs: a header declaring more than the limits fails at once, before the
// decoder allocates the image (15000x15000 would be 675 MB of RGB).
TEST(ReadRgbImageTest, AHeaderDeclaringAHugeImageIsRefusedBeforeDecoding) {
  const fs::path dir = MakeScratchDir("io_bomb");
  WriteBytes(dir / "bomb.png", testing::PngDeclaringSize(15000, 15000));
  ExpectReadError(dir / "bomb.png", "the PNG header declares 15000x15000 pixels");
  WriteBytes(dir / "wide.png", testing::PngDeclaringSize(30000, 10));
  ExpectReadError(dir / "wide.png", "declares 30000x10 pixels");
  // The helper's PNG is valid: at a sane size it decodes.
  WriteBytes(dir / "small.png", testing::PngDeclaringSize(40, 1));
  EXPECT_EQ(ReadRgbImage((dir / "small.png").string()).size(), cv::Size(40, 1));

  // A JPEG's size is in its start-of-frame segment.
  std::string jpeg = EncodeJpeg(Gradient({64, 48}));
  const size_t sof = jpeg.find("\xFF\xC0");
  ASSERT_NE(sof, std::string::npos);
  jpeg[sof + 5] = '\x75', jpeg[sof + 6] = '\x30';  // height 30000
  jpeg[sof + 7] = '\x75', jpeg[sof + 8] = '\x30';  // width 30000
  WriteBytes(dir / "bomb.jpg", jpeg);
  ExpectReadError(dir / "bomb.jpg", "the JPEG header declares 30000x30000 pixels");
}

// Only regular files are read: a device (here /dev/zero, which never ends) is refused at once.
TEST(ReadRgbImageTest, ADeviceIsNotRead) {
  const fs::path link = MakeScratchDir("io_device") / "zero.png";
  fs::create_symlink("/dev/zero", link);
  ExpectReadError(link, "is not a regular file");
}

// A file larger than any image is refused from its size, not read into memory.
TEST(ReadRgbImageTest, AFileLargerThanAnyImageIsNotRead) {
  const fs::path path = MakeScratchDir("io_large") / "large.png";
  WriteBytes(path, std::string("\x89PNG\r\n\x1a\n", 8));
  fs::resize_file(path, static_cast<uintmax_t>(kMaxImageFileBytes) + 1);  // sparse
  ExpectReadError(path, "bytes an image may have");
}

// A link that loops is reported as such, not as a missing file.
TEST(ReadRgbImageTest, ASymlinkLoopIsNamed) {
  const fs::path dir = MakeScratchDir("io_loop");
  fs::create_symlink(dir / "b.png", dir / "a.png");
  fs::create_symlink(dir / "a.png", dir / "b.png");
  ExpectReadError(dir / "a.png", "symbolic links");
}

TEST(WriteRgbPngTest, RoundTrip) {
  const fs::path path = MakeScratchDir("io_round_trip") / "image.png";
  cv::Mat image(17, 23, CV_8UC3);
  cv::RNG(11).fill(image, cv::RNG::UNIFORM, 0, 256);
  WriteRgbPng(path.string(), image);
  EXPECT_EQ(cv::norm(ReadRgbImage(path.string()), image, cv::NORM_INF), 0);
}

TEST(WriteRgbPngTest, ErrorsNameThePath) {
  const fs::path dir = MakeScratchDir("io_write_errors");
  const std::string no_dir = (dir / "no_such_dir" / "image.png").string();
  const std::string wrong_type = (dir / "gray.png").string();
  for (const auto& [path, image] :
       {std::pair{no_dir, Gradient({4, 4})}, std::pair{wrong_type, cv::Mat(4, 4, CV_8UC1)}}) {
    try {
      WriteRgbPng(path, image);
      ADD_FAILURE() << path << ": expected ImageError or OutputError";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  EXPECT_FALSE(fs::exists(wrong_type));
}

}  // namespace
}  // namespace depth_hints
