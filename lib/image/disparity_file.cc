#include "image/disparity_file.h"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "image/image_header.h"
#include "image/image_io.h"
#include "image/npy_image.h"

namespace depth_hints {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& problem) {
  throw ImageError(path + ": " + problem);
}

// The bytes of a regular file of at most kMaxImageFileBytes.
uint64_t CheckedFileBytes(const std::string& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (status.type() == std::filesystem::file_type::not_found) Fail(path, "no such file");
  if (error) Fail(path, "cannot access: " + error.message());
  if (!std::filesystem::is_regular_file(status)) Fail(path, "is not a regular file");
  const uintmax_t bytes = std::filesystem::file_size(path, error);
  if (error) Fail(path, "cannot access: " + error.message());
  if (bytes > static_cast<uintmax_t>(kMaxImageFileBytes)) {
    Fail(path, fmt::format("the file is {} bytes, more than the {} bytes read", bytes,
                           kMaxImageFileBytes));
  }
  return bytes;
}

// Decodes a grey PNG of `depth` (CV_8U or CV_16U) without conversion, its declared size checked
// first.
cv::Mat ReadGreyPng(const std::string& path, int depth, const char* what) {
  CheckedFileBytes(path);
  const cv::Size declared = ReadImageSize(path);
  if (!WithinImageLimits(declared.width, declared.height)) {
    Fail(path, fmt::format("the header declares {}x{} pixels; at most {} px a side and {} px in "
                           "all are read",
                           declared.width, declared.height, kMaxImageSide, kMaxImagePixels));
  }
  const cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) Fail(path, fmt::format("cannot read {} (missing or not an image)", what));
  if (image.type() != CV_MAKETYPE(depth, 1)) {
    Fail(path,
         fmt::format("{} must be a {}-bit one-channel PNG, this has {} channel(s) of {} bits", what,
                     depth == CV_16U ? 16 : 8, image.channels(), image.depth() == CV_16U ? 16 : 8));
  }
  return image;
}

// The next blank-separated token of a PFM header.
std::string HeaderToken(std::istream& file) {
  std::string token;
  file >> token;
  return token;
}

}  // namespace

cv::Mat ReadKitti16BitMap(const std::string& path) {
  cv::Mat disparity;
  ReadGreyPng(path, CV_16U, "a KITTI 16-bit map").convertTo(disparity, CV_32F, 1.0 / 256.0);
  return disparity;
}

cv::Mat ReadPfmValues(const std::string& path) {
  const uint64_t file_bytes = CheckedFileBytes(path);
  std::ifstream file(path, std::ios::binary);
  if (!file) Fail(path, "cannot open the PFM file");
  const std::string magic = HeaderToken(file);
  if (magic != "Pf") {
    Fail(path, fmt::format("not a one-channel PFM (starts with '{}', expected 'Pf')",
                           magic.substr(0, 8)));
  }
  int width = 0, height = 0;
  double scale = 0.0;
  if (!(file >> width >> height >> scale) || width <= 0 || height <= 0 || scale == 0.0 ||
      !std::isspace(file.get())) {
    Fail(path, "bad PFM header (width height scale)");
  }
  if (!WithinImageLimits(width, height)) {
    Fail(path, fmt::format("the PFM header declares {}x{} pixels; at most {} px a side and {} px "
                           "in all are read",
                           width, height, kMaxImageSide, kMaxImagePixels));
  }
  const uint64_t data_bytes =
      uint64_t{sizeof(float)} * static_cast<uint64_t>(width) * static_cast<uint64_t>(height);
  const uint64_t header_bytes = static_cast<uint64_t>(file.tellg());
  if (header_bytes + data_bytes > file_bytes) {
    Fail(path, fmt::format("truncated PFM: {}x{} floats expected", width, height));
  }
  cv::Mat values(height, width, CV_32FC1);
  const std::streamsize row_bytes = static_cast<std::streamsize>(width) * sizeof(float);
  for (int row = height - 1; row >= 0; --row) {
    if (!file.read(reinterpret_cast<char*>(values.ptr<float>(row)), row_bytes)) {
      Fail(path, fmt::format("truncated PFM: {}x{} floats expected", width, height));
    }
  }
  const bool little_endian_file = scale < 0.0;
  constexpr bool kLittleEndianHost = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;
  if (little_endian_file != kLittleEndianHost) {
    for (int row = 0; row < height; ++row) {
      uint32_t* words = values.ptr<uint32_t>(row);
      for (int col = 0; col < width; ++col) words[col] = __builtin_bswap32(words[col]);
    }
  }
  return values;
}

cv::Mat ReadPfmDisparityMap(const std::string& path) {
  cv::Mat disparity = ReadPfmValues(path);
  disparity.forEach<float>([](float& value, const int*) {
    if (!std::isfinite(value)) value = 0.f;
  });
  return disparity;
}

cv::Mat ReadScaledPngMap(const std::string& path, double scale) {
  if (!(scale > 0.0))
    Fail(path, fmt::format("the disparity scale must be positive, got {}", scale));
  cv::Mat disparity;
  ReadGreyPng(path, CV_8U, "a Middlebury disparity map").convertTo(disparity, CV_32F, 1.0 / scale);
  return disparity;
}

cv::Mat ReadDisparityFile(const std::string& path) {
  const std::string extension = std::filesystem::path(path).extension().string();
  cv::Mat disparity;
  if (extension == ".png") {
    disparity = ReadKitti16BitMap(path);
  } else if (extension == ".npy") {
    disparity = ReadFloatNpyImage(path, "disparity map");
  } else if (extension == ".pfm") {
    disparity = ReadPfmValues(path);
  } else {
    Fail(path, "a disparity map must be a .png (16-bit, value / 256), .npy (float32) or .pfm");
  }
  disparity.forEach<float>([](float& value, const int*) {
    if (!(std::isfinite(value) && value > 0.f)) value = 0.f;
  });
  return disparity;
}

}  // namespace depth_hints
