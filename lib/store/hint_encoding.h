// Compresses a hint into the exact bytes of HDF5's shuffle + deflate filter pipeline, so that
// the costly part runs on any thread and the writer only stores finished chunks.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "store/hint_store.h"

namespace depth_hints {

struct EncodedHint {
  cv::Size size;                         // of the hint images, checked by the writer
  std::vector<uint8_t> disparity_chunk;  // shuffle(2-byte) + deflate of the int16 image
  std::vector<uint8_t> setting_chunk;    // shuffle(1-byte) + deflate of the uint8 image
  std::vector<uint8_t> confidence_chunk{};  // the same of the confidence; empty without one
};

constexpr int kDefaultDeflateLevel = 4;

// The chunks HDF5 would store for `hint` (little-endian int16, C order) when deflating at
// `deflate_level` (0..9; any level decodes, the store's datasets advertise the default).
// The confidence is encoded when the hint has one. Thread-safe; does not touch HDF5. Throws
// std::invalid_argument on a bad type, size or level.
EncodedHint EncodeHint(const FusedHint& hint, int deflate_level = kDefaultDeflateLevel);

}  // namespace depth_hints
