#include "store/npy_export.h"

#include <fmt/format.h>

#include <string_view>

#include "store/hint_store.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, ".npy export writes '<f4' from memory");

namespace depth_hints {
namespace {

// The .npy 1.0 preamble numpy 1.24 writes for a C-order float32 array of shape (1, rows, cols):
// magic, version, little-endian header length, then the header dict, which numpy follows with
// spare spaces for growing the first axis to 21 digits and pads with spaces and a newline to a
// multiple of 64 bytes in all.
std::string NpyPreamble(int rows, int cols) {
  constexpr size_t kAlignment = 64;
  constexpr size_t kGrowthAxisDigits = 21;
  constexpr char kMagic[] = "\x93NUMPY\x01\x00";
  constexpr size_t kMagicSize = sizeof(kMagic) - 1;  // without the terminating null
  const std::string first_axis = "1";
  std::string header =
      fmt::format("{{'descr': '<f4', 'fortran_order': False, 'shape': ({}, {}, {}), }}", first_axis,
                  rows, cols);
  header.append(kGrowthAxisDigits - first_axis.size(), ' ');
  const size_t unpadded = kMagicSize + 2 + header.size() + 1;
  header.append(kAlignment - unpadded % kAlignment, ' ');
  header += '\n';
  std::string preamble(kMagic, kMagicSize);
  preamble += static_cast<char>(header.size() & 0xff);
  preamble += static_cast<char>(header.size() >> 8);
  return preamble + header;
}

}  // namespace

void WriteNpyDepth(const std::string& path, const cv::Mat& depth, const OutputRule& rule) {
  if (depth.type() != CV_32FC1 || depth.dims != 2) {
    throw StoreError(path, "cannot write .npy file: depth must be a 2-D CV_32FC1 image");
  }
  OutputFile file(path, rule);
  file.Write(NpyPreamble(depth.rows, depth.cols));
  for (int y = 0; y < depth.rows; ++y) {
    file.Write(std::string_view(reinterpret_cast<const char*>(depth.ptr<float>(y)),
                                sizeof(float) * static_cast<size_t>(depth.cols)));
  }
  file.Commit();
}

}  // namespace depth_hints
