#include "image/npy_image.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <regex>
#include <vector>
#include <xtensor/xnpy.hpp>

#include "dataset/input_text.h"
#include "image/image_io.h"

namespace depth_hints {
namespace {

// The shape a .npy header declares, checked against the image limits and against the bytes the
// file holds, so that what is allocated next is at most what the file holds. Reads the header
// only; leaves `file` at its start.
void CheckDeclaredNpyShape(const std::string& path, const std::string& what, std::ifstream& file) {
  char start[12] = {};
  file.read(start, sizeof(start));
  if (!file || std::memcmp(start, "\x93NUMPY", 6) != 0) {
    throw ImageError(fmt::format("{}: not a .npy file (no NUMPY magic)", path));
  }
  const bool version_1 = start[6] == 1;
  const uint32_t header_bytes =
      version_1 ? uint32_t{uint8_t(start[8])} | uint32_t{uint8_t(start[9])} << 8
                : uint32_t{uint8_t(start[8])} | uint32_t{uint8_t(start[9])} << 8 |
                      uint32_t{uint8_t(start[10])} << 16 | uint32_t{uint8_t(start[11])} << 24;
  const uint64_t data_offset = (version_1 ? 10 : 12) + uint64_t{header_bytes};
  file.seekg(0, std::ios::end);
  const uint64_t file_bytes = static_cast<uint64_t>(std::max<std::streamoff>(file.tellg(), 0));
  if (data_offset > file_bytes) {
    throw ImageError(
        fmt::format("{}: truncated .npy file (its header declares {} bytes)", path, header_bytes));
  }
  std::string header(header_bytes, '\0');
  file.seekg(version_1 ? 10 : 12);
  file.read(header.data(), header.size());
  std::smatch shape;
  if (!file || !std::regex_search(header, shape, std::regex(R"('shape'\s*:\s*\(([^)]*)\))"))) {
    throw ImageError(fmt::format("{}: not a .npy file (no shape in its header)", path));
  }
  std::vector<uint64_t> sides;
  const std::string numbers = shape[1];
  const std::regex side(R"(\d{1,12})");
  for (auto it = std::sregex_iterator(numbers.begin(), numbers.end(), side);
       it != std::sregex_iterator(); ++it) {
    sides.push_back(std::stoull(it->str()));
  }
  const bool single_image = sides.size() == 2 || (sides.size() == 3 && sides[0] == 1);
  if (!single_image) {
    throw ImageError(fmt::format("{}: a {} has shape (1, H, W) or (H, W), this has ({})", path,
                                 what, ShortText(numbers, 80)));
  }
  const uint64_t rows = sides[sides.size() - 2], cols = sides[sides.size() - 1];
  if (!WithinImageLimits(static_cast<int64_t>(cols), static_cast<int64_t>(rows))) {
    throw ImageError(fmt::format(
        "{}: the .npy header declares {}x{} pixels; at most {} px a side and {} px in all are read",
        path, cols, rows, kMaxImageSide, kMaxImagePixels));
  }
  if (data_offset + rows * cols * sizeof(float) != file_bytes) {
    throw ImageError(fmt::format(
        "{}: the .npy header declares {}x{} float32 pixels ({} bytes), the file holds {} bytes of "
        "data",
        path, cols, rows, rows * cols * sizeof(float), file_bytes - data_offset));
  }
  file.seekg(0);
}

}  // namespace

cv::Mat ReadFloatNpyImage(const std::string& path, const std::string& what) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw ImageError(fmt::format("{}: cannot open the {}", path, what));
  CheckDeclaredNpyShape(path, what, file);
  xt::xarray<float> array;
  try {
    array = xt::load_npy<float, xt::layout_type::row_major>(file);
  } catch (const std::runtime_error& error) {
    throw ImageError(
        fmt::format("{}: not a float32 C-order .npy {}: {}", path, what, error.what()));
  }
  if (!file) throw ImageError(fmt::format("{}: truncated .npy file", path));
  const auto& shape = array.shape();
  const bool single_image = shape.size() == 2 || (shape.size() == 3 && shape[0] == 1);
  if (!single_image || array.size() == 0) {
    throw ImageError(fmt::format("{}: a {} has shape (1, H, W) or (H, W), this has {} dimension(s)",
                                 path, what, shape.size()));
  }
  const int rows = static_cast<int>(shape[shape.size() - 2]);
  const int cols = static_cast<int>(shape[shape.size() - 1]);
  return cv::Mat(rows, cols, CV_32FC1, array.data()).clone();
}

}  // namespace depth_hints
