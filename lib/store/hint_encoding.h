// Compresses a hint into the exact bytes of HDF5's filter pipeline of the store's codec (shuffle +
// deflate, or SZIP for the disparity), so that the costly part runs on any thread and the writer
// only stores finished chunks.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "fusion/fusion.h"
#include "store/hint_store.h"
#include "store/store_codec.h"

namespace depth_hints {

struct EncodedHint {
  cv::Size size;  // of the hint images, checked by the writer
  // shuffle(2-byte) + deflate, or SZIP + Fletcher-32, of the int16 image
  std::vector<uint8_t> disparity_chunk;
  std::vector<uint8_t> setting_chunk;       // shuffle(1-byte) + deflate of the uint8 image
  std::vector<uint8_t> confidence_chunk{};  // the same of the confidence; empty without one
};

// zlib's levels 1-3 (greedy matching) code the disparity's noisy low bytes both smaller and
// faster than 4-9 (lazy matching) on KITTI hints; 2 is the smallest of the fast ones
// (docs/store-format.md).
constexpr int kDefaultDeflateLevel = 2;
constexpr unsigned kSzipPixelsPerBlock = 8;

// The SZIP filter parameters HDF5 gives a dataset of (1, height, width) chunks of `bits`-bit
// little-endian integers made with H5Pset_szip(H5_SZIP_NN_OPTION_MASK, kSzipPixelsPerBlock), in
// its order: options mask, pixels per block, bits per pixel, pixels per scanline. The writer
// checks that HDF5 agrees.
std::array<unsigned, 4> SzipParameters(int width, int height, int bits);

// HDF5's Fletcher-32 checksum of `size` bytes (its filter H5Pset_fletcher32, which appends it
// to the chunk little-endian): 16-bit big-endian words, an odd last byte as the high byte of one.
uint32_t Fletcher32(const uint8_t* data, size_t size);

// The chunks HDF5 would store for `hint` (little-endian int16, C order) under `codec`: deflate
// at `deflate_level` (0..9; any level decodes, the store's datasets advertise the default), and
// for kSzip the disparity with SzipParameters followed by Fletcher32 of the SZIP bytes. The
// confidence is encoded when the hint has one. Thread-safe; does not touch HDF5. Throws
// std::invalid_argument on a bad type, size or level.
EncodedHint EncodeHint(const FusedHint& hint, int deflate_level = kDefaultDeflateLevel,
                       StoreCodec codec = StoreCodec::kDeflate);

}  // namespace depth_hints
