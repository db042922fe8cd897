#include "store/hint_encoding.h"

#include <zlib.h>

#include <new>
#include <stdexcept>
#include <string>

// The chunks hold the file's little-endian types; the in-memory images are used as they are.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "hint encoding assumes little endian");

namespace depth_hints {
namespace {

// HDF5's shuffle filter: byte k of every element goes to plane k, planes in order. For 1-byte
// elements this is the identity, as in HDF5.
std::vector<uint8_t> Shuffle(const cv::Mat& image) {
  const cv::Mat continuous = image.isContinuous() ? image : image.clone();
  const size_t element_size = continuous.elemSize();
  const size_t count = continuous.total();
  const uint8_t* bytes = continuous.ptr<uint8_t>();
  std::vector<uint8_t> shuffled(count * element_size);
  for (size_t plane = 0; plane < element_size; ++plane) {
    uint8_t* out = shuffled.data() + plane * count;
    for (size_t i = 0; i < count; ++i) out[i] = bytes[i * element_size + plane];
  }
  return shuffled;
}

// HDF5's deflate filter: one zlib stream made by compress2 at `level`.
std::vector<uint8_t> Deflate(const std::vector<uint8_t>& bytes, int level) {
  uLongf size = compressBound(bytes.size());
  std::vector<uint8_t> compressed(size);
  const int status = compress2(compressed.data(), &size, bytes.data(), bytes.size(), level);
  if (status == Z_MEM_ERROR) throw std::bad_alloc();
  if (status != Z_OK) {
    throw std::runtime_error("zlib compress2 failed with status " + std::to_string(status));
  }
  compressed.resize(size);
  return compressed;
}

}  // namespace

EncodedHint EncodeHint(const FusedHint& hint, int deflate_level) {
  if (hint.disparity.type() != CV_16SC1 || hint.setting.type() != CV_8UC1) {
    throw std::invalid_argument("EncodeHint needs a CV_16SC1 disparity and a CV_8UC1 setting map");
  }
  if (hint.disparity.size() != hint.setting.size() || hint.disparity.empty()) {
    throw std::invalid_argument(
        "EncodeHint needs non-empty disparity and setting maps of one size");
  }
  if (!hint.confidence.empty() &&
      (hint.confidence.type() != CV_8UC1 || hint.confidence.size() != hint.disparity.size())) {
    throw std::invalid_argument("EncodeHint needs a CV_8UC1 confidence of the hint's size");
  }
  if (deflate_level < 0 || deflate_level > 9) {
    throw std::invalid_argument("deflate level must be 0..9, got " + std::to_string(deflate_level));
  }
  EncodedHint encoded;
  encoded.size = hint.disparity.size();
  encoded.disparity_chunk = Deflate(Shuffle(hint.disparity), deflate_level);
  encoded.setting_chunk = Deflate(Shuffle(hint.setting), deflate_level);
  if (!hint.confidence.empty()) {
    encoded.confidence_chunk = Deflate(Shuffle(hint.confidence), deflate_level);
  }
  return encoded;
}

}  // namespace depth_hints
