#include "dataset/split_list.h"

#include <fmt/format.h>
#include <openssl/evp.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "dataset/input_text.h"

namespace depth_hints {
namespace {

std::vector<std::string_view> SplitOnWhitespace(std::string_view text) {
  std::vector<std::string_view> fields;
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    const size_t start = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i > start) fields.push_back(text.substr(start, i - start));
  }
  return fields;
}

bool IsBlank(std::string_view text) { return SplitOnWhitespace(text).empty(); }

SplitLine Malformed(SplitLine line, std::string_view text, std::string reason) {
  line.error =
      fmt::format("malformed split line {}: '{}': {}", line.line_number, ShortText(text), reason);
  return line;
}

}  // namespace

SplitLine ParseSplitLine(std::string_view text, int line_number) {
  SplitLine line;
  line.line_number = line_number;
  line.text = EscapeText(text);
  const std::vector<std::string_view> fields = SplitOnWhitespace(text);
  if (fields.size() != 3) {
    return Malformed(std::move(line), text,
                     fmt::format("expected '<sequence> <frame> <l|r>', got {} "
                                 "field(s)",
                                 fields.size()));
  }
  const std::string_view frame_text = fields[1];
  int frame = -1;
  const auto [end, error] =
      std::from_chars(frame_text.data(), frame_text.data() + frame_text.size(), frame);
  if (error != std::errc() || end != frame_text.data() + frame_text.size() || frame < 0 ||
      frame_text.size() > 10) {
    return Malformed(
        std::move(line), text,
        fmt::format("frame '{}' is not a non-negative integer", ShortText(frame_text)));
  }
  if (fields[2] != "l" && fields[2] != "r") {
    return Malformed(std::move(line), text,
                     fmt::format("side '{}' is not 'l' or 'r'", ShortText(fields[2])));
  }
  const std::string unsafe = UnsafeNameReason(fields[0]);
  if (!unsafe.empty()) {
    return Malformed(
        std::move(line), text,
        fmt::format("sequence '{}' cannot be a folder name: {}", ShortText(fields[0]), unsafe));
  }
  line.id = ImageId{std::string(fields[0]), frame, fields[2] == "l" ? Side::kLeft : Side::kRight};
  return line;
}

SplitList ReadSplitList(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw std::runtime_error(
        fmt::format("cannot read split list {}: {}", path, std::strerror(errno)));
  }
  std::stringstream buffer;
  buffer << file.rdbuf();
  if (file.bad()) throw std::runtime_error(fmt::format("cannot read split list {}", path));
  const std::string bytes = buffer.str();

  SplitList list;
  list.path = path;
  list.sha256 = Sha256Hex(bytes);
  std::map<std::tuple<std::string, int, Side>, int> first_line_of;
  constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
  std::istringstream lines(bytes.compare(0, kByteOrderMark.size(), kByteOrderMark) == 0
                               ? bytes.substr(kByteOrderMark.size())
                               : bytes);
  std::string text;
  for (int line_number = 1; std::getline(lines, text); ++line_number) {
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (IsBlank(text)) continue;
    SplitLine line = ParseSplitLine(text, line_number);
    if (line.id) {
      const auto key = std::make_tuple(line.id->sequence, line.id->frame, line.id->side);
      const auto [it, inserted] = first_line_of.emplace(key, line_number);
      if (!inserted) {
        line.error = fmt::format("split line {}: '{}' lists the same image as line {}", line_number,
                                 ShortText(line.text), it->second);
        line.id.reset();
      }
    }
    list.lines.push_back(std::move(line));
  }
  return list;
}

void WriteSplitList(const std::string& path, const std::vector<ImageId>& images,
                    const OutputRule& rule) {
  std::string text;
  for (const ImageId& id : images) text += ToString(id) + '\n';
  WriteOutputFile(path, text, rule);
}

std::string Sha256Hex(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256 computation failed");
  }
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) hex += fmt::format("{:02x}", digest[i]);
  return hex;
}

}  // namespace depth_hints
