#include "store/hint_encoding.h"

#include <zlib.h>

extern "C" {  // libaec's szlib.h declares C functions without saying so
#include <szlib.h>
}

#include <algorithm>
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

// How the planes of a shuffled chunk are best compressed (measured on KITTI hints): a disparity's
// low bytes need zlib's match search; its high bytes and the one-byte maps are long runs, which
// Z_RLE codes in fewer bytes and about half the time.
enum class PlaneCoding { kMatches, kRuns };

// HDF5's deflate filter: one zlib stream of the planes of `shuffled` (equal parts, in order),
// each coded as `planes` says, at `level` (0 stores them all). Any inflater decodes it as one.
std::vector<uint8_t> Deflate(const std::vector<uint8_t>& shuffled,
                             const std::vector<PlaneCoding>& planes, int level) {
  const auto strategy = [&](size_t plane) {
    return planes[plane] == PlaneCoding::kRuns ? Z_RLE : Z_DEFAULT_STRATEGY;
  };
  z_stream stream{};
  int status = deflateInit2(&stream, level, Z_DEFLATED, 15, 8, strategy(0));
  if (status == Z_MEM_ERROR) throw std::bad_alloc();
  if (status != Z_OK)
    throw std::runtime_error("zlib deflateInit2 failed: " + std::to_string(status));
  // Room for stored blocks (the worst case) and one block end per plane.
  std::vector<uint8_t> compressed(deflateBound(&stream, shuffled.size()) + 64 * planes.size());
  stream.next_out = compressed.data();
  stream.avail_out = static_cast<uInt>(compressed.size());
  const size_t plane_bytes = shuffled.size() / planes.size();
  for (size_t plane = 0; plane < planes.size() && status == Z_OK; ++plane) {
    if (plane > 0 && strategy(plane) != strategy(plane - 1)) {
      status = deflateParams(&stream, level, strategy(plane));  // ends the block coded so far
    }
    stream.next_in = const_cast<Bytef*>(shuffled.data() + plane * plane_bytes);
    stream.avail_in = static_cast<uInt>(plane_bytes);
    if (status == Z_OK)
      status = deflate(&stream, plane + 1 == planes.size() ? Z_FINISH : Z_NO_FLUSH);
  }
  const size_t size = stream.total_out;
  deflateEnd(&stream);
  if (status == Z_MEM_ERROR) throw std::bad_alloc();
  if (status != Z_STREAM_END)
    throw std::runtime_error("zlib deflate failed: " + std::to_string(status));
  compressed.resize(size);
  return compressed;
}

// HDF5's SZIP filter: the uncompressed size as a little-endian uint32, then libaec's szlib
// stream of the image's samples; then HDF5's Fletcher-32 filter: their checksum, little-endian.
std::vector<uint8_t> SzipWithChecksum(const cv::Mat& image) {
  const cv::Mat continuous = image.isContinuous() ? image : image.clone();
  const std::array<unsigned, 4> parameters = SzipParameters(
      continuous.cols, continuous.rows, static_cast<int>(continuous.elemSize1() * 8));
  SZ_com_t szip{};
  szip.options_mask = static_cast<int>(parameters[0]);
  szip.pixels_per_block = static_cast<int>(parameters[1]);
  szip.bits_per_pixel = static_cast<int>(parameters[2]);
  szip.pixels_per_scanline = static_cast<int>(parameters[3]);
  const size_t bytes = continuous.total() * continuous.elemSize();
  if (bytes > UINT32_MAX) throw std::invalid_argument("an SZIP chunk holds at most 4 GB");
  // Room for data that does not compress (SZIP's worst case adds a few bits per block).
  std::vector<uint8_t> compressed(4 + bytes + bytes / 8 + 1024);
  for (int k = 0; k < 4; ++k) compressed[k] = static_cast<uint8_t>(bytes >> (8 * k));
  size_t size = compressed.size() - 4;
  const int status =
      SZ_BufftoBuffCompress(compressed.data() + 4, &size, continuous.ptr<uint8_t>(), bytes, &szip);
  if (status == SZ_MEM_ERROR) throw std::bad_alloc();
  if (status != SZ_OK) {
    throw std::runtime_error("SZIP compression failed with status " + std::to_string(status));
  }
  compressed.resize(4 + size);
  const uint32_t checksum = Fletcher32(compressed.data(), compressed.size());
  for (int k = 0; k < 4; ++k) compressed.push_back(static_cast<uint8_t>(checksum >> (8 * k)));
  return compressed;
}

// One of Fletcher-32's sums reduced modulo 65535, keeping it below 2^17.
uint32_t FoldSum(uint32_t sum) { return (sum & 0xffff) + (sum >> 16); }

}  // namespace

uint32_t Fletcher32(const uint8_t* data, size_t size) {
  // 360 words is the most that can be summed before a 32-bit sum could overflow.
  constexpr size_t kWordsPerFold = 360;
  uint32_t low = 0, high = 0;
  size_t words = size / 2;
  while (words > 0) {
    const size_t block = std::min(words, kWordsPerFold);
    for (size_t k = 0; k < block; ++k, data += 2) {
      low += static_cast<uint32_t>(data[0]) << 8 | data[1];
      high += low;
    }
    words -= block;
    low = FoldSum(low);
    high = FoldSum(high);
  }
  if (size % 2 != 0) {
    low += static_cast<uint32_t>(*data) << 8;
    high += low;
    low = FoldSum(low);
    high = FoldSum(high);
  }
  return FoldSum(high) << 16 | FoldSum(low);
}

std::array<unsigned, 4> SzipParameters(int width, int height, int bits) {
  // As HDF5 1.10's H5Pset_szip and set_local do: K13 and raw always, the byte order of the type;
  // the scanline is the chunk's fastest dimension, at most 128 blocks.
  const unsigned mask =
      SZ_ALLOW_K13_OPTION_MASK | SZ_RAW_OPTION_MASK | SZ_NN_OPTION_MASK | SZ_LSB_OPTION_MASK;
  const unsigned most = kSzipPixelsPerBlock * SZ_MAX_BLOCKS_PER_SCANLINE;
  const auto fastest = static_cast<unsigned>(width);
  unsigned scanline = 0;
  if (fastest < kSzipPixelsPerBlock) {
    scanline = std::min(most, fastest * static_cast<unsigned>(height));
  } else {
    scanline = fastest <= SZ_MAX_PIXELS_PER_SCANLINE ? std::min(most, fastest) : most;
  }
  return {mask, kSzipPixelsPerBlock, static_cast<unsigned>(bits), scanline};
}

EncodedHint EncodeHint(const FusedHint& hint, int deflate_level, StoreCodec codec) {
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
  encoded.disparity_chunk =
      codec == StoreCodec::kSzip
          ? SzipWithChecksum(hint.disparity)
          : Deflate(Shuffle(hint.disparity), {PlaneCoding::kMatches, PlaneCoding::kRuns},
                    deflate_level);
  encoded.setting_chunk = Deflate(Shuffle(hint.setting), {PlaneCoding::kRuns}, deflate_level);
  if (!hint.confidence.empty()) {
    encoded.confidence_chunk =
        Deflate(Shuffle(hint.confidence), {PlaneCoding::kMatches}, deflate_level);
  }
  return encoded;
}

}  // namespace depth_hints
