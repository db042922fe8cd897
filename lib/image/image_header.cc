#include "image/image_header.h"

#include <fmt/format.h>

#include <cstdint>
#include <fstream>
#include <vector>

#include "image/image_io.h"

namespace depth_hints {
namespace {

constexpr size_t kMaxHeaderBytes = 1 << 20;

uint32_t BigEndian(const std::vector<unsigned char>& bytes, size_t at, int count) {
  uint32_t value = 0;
  for (int i = 0; i < count; ++i) value = value << 8 | bytes[at + i];
  return value;
}

}  // namespace

cv::Size ReadImageSize(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw ImageError(fmt::format("{}: cannot open", path));
  std::vector<unsigned char> bytes(kMaxHeaderBytes);
  file.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<size_t>(file.gcount()));
  const auto cut_short = [&] { return ImageError(fmt::format("{}: header cut short", path)); };
  static const unsigned char kPng[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() >= 8 && std::equal(kPng, kPng + 8, bytes.begin())) {
    if (bytes.size() < 24 || std::string(bytes.begin() + 12, bytes.begin() + 16) != "IHDR") {
      throw cut_short();
    }
    return {static_cast<int>(BigEndian(bytes, 16, 4)), static_cast<int>(BigEndian(bytes, 20, 4))};
  }
  if (bytes.size() >= 2 && bytes[0] == 0xFF && bytes[1] == 0xD8) {
    size_t at = 2;
    while (at + 4 <= bytes.size()) {
      if (bytes[at] != 0xFF) throw ImageError(fmt::format("{}: bad JPEG marker", path));
      const unsigned char marker = bytes[at + 1];
      if (marker == 0xFF) {  // fill byte
        ++at;
        continue;
      }
      const size_t length = BigEndian(bytes, at + 2, 2);
      // SOF0..SOF15 except DHT (C4), JPG (C8) and DAC (CC) carry the frame size.
      if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
        if (at + 9 > bytes.size()) throw cut_short();
        return {static_cast<int>(BigEndian(bytes, at + 7, 2)),
                static_cast<int>(BigEndian(bytes, at + 5, 2))};
      }
      at += 2 + length;
    }
    throw cut_short();
  }
  throw ImageError(fmt::format("{}: neither a PNG nor a JPEG file", path));
}

}  // namespace depth_hints
