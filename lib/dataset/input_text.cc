#include "dataset/input_text.h"

#include <fmt/format.h>

#include <cstdint>

namespace depth_hints {
namespace {

// The length of the valid UTF-8 sequence starting at text[i] (1..4), or 0 when none starts
// there (stray continuation byte, overlong form, surrogate, beyond U+10FFFF, cut short).
size_t Utf8SequenceLength(std::string_view text, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<uint8_t>(text[k]); };
  const uint8_t lead = byte(i);
  if (lead < 0x80) return 1;
  size_t length = 0;
  uint32_t low = 0, high = 0;  // the second byte's allowed range
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2, low = 0x80, high = 0xBF;
  } else if (lead == 0xE0) {
    length = 3, low = 0xA0, high = 0xBF;
  } else if (lead == 0xED) {
    length = 3, low = 0x80, high = 0x9F;
  } else if (lead >= 0xE1 && lead <= 0xEF) {
    length = 3, low = 0x80, high = 0xBF;
  } else if (lead == 0xF0) {
    length = 4, low = 0x90, high = 0xBF;
  } else if (lead >= 0xF1 && lead <= 0xF3) {
    length = 4, low = 0x80, high = 0xBF;
  } else if (lead == 0xF4) {
    length = 4, low = 0x80, high = 0x8F;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (size_t k = 2; k < length; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return length;
}

bool IsControl(uint8_t byte) { return byte < 0x20 || byte == 0x7F; }

}  // namespace

std::string UnsafeNameReason(std::string_view name) {
  if (name.empty()) return "it is empty";
  if (name.size() > kMaxImageNameBytes) {
    return fmt::format("it is {} bytes long (at most {})", name.size(), kMaxImageNameBytes);
  }
  for (size_t i = 0; i < name.size();) {
    const uint8_t byte = static_cast<uint8_t>(name[i]);
    if (byte == 0) return fmt::format("it holds a NUL byte at byte {}", i + 1);
    if (IsControl(byte)) return fmt::format("it holds control character \\x{:02x}", byte);
    if (byte == '\\') return "it holds a backslash";
    const size_t length = Utf8SequenceLength(name, i);
    if (length == 0) return fmt::format("it is not valid UTF-8 (byte {})", i + 1);
    i += length;
  }
  if (name.front() == '/') return "it is an absolute path";
  for (size_t start = 0; start <= name.size();) {
    const size_t end = std::min(name.find('/', start), name.size());
    const std::string_view part = name.substr(start, end - start);
    if (part.empty()) return "it has an empty path part ('//' or a '/' at the end)";
    if (part == "." || part == "..") {
      return fmt::format("it has a '{}' path part: it must name a folder inside the output", part);
    }
    start = end + 1;
  }
  return {};
}

std::string EscapeText(std::string_view text) {
  std::string escaped;
  escaped.reserve(text.size());
  for (size_t i = 0; i < text.size();) {
    const uint8_t byte = static_cast<uint8_t>(text[i]);
    const size_t length = Utf8SequenceLength(text, i);
    if (length == 0 || IsControl(byte)) {
      escaped += fmt::format("\\x{:02x}", byte);
      ++i;
    } else {
      escaped.append(text.substr(i, length));
      i += length;
    }
  }
  return escaped;
}

std::string ShortText(std::string_view text, size_t max_bytes) {
  if (text.size() <= max_bytes) return EscapeText(text);
  size_t cut = max_bytes;  // not inside a UTF-8 sequence
  while (cut > 0 && (static_cast<uint8_t>(text[cut]) & 0xC0) == 0x80) --cut;
  return fmt::format("{}... ({} bytes)", EscapeText(text.substr(0, cut)), text.size());
}

}  // namespace depth_hints
