#include "dataset/manifest_lines.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dataset/input_text.h"
#include "dataset/split_list.h"

namespace depth_hints {

namespace fs = std::filesystem;

std::string ReadWholeFile(const std::string& path, const char* what) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw std::runtime_error(
        fmt::format("cannot read {} {}: {}", what, path, std::strerror(errno)));
  }
  std::stringstream buffer;
  buffer << file.rdbuf();
  if (file.bad()) throw std::runtime_error(fmt::format("cannot read {} {}", what, path));
  return buffer.str();
}

std::string_view TrimBlanks(std::string_view text) {
  const size_t first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

std::optional<double> ParseNumber(std::string_view text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::string AbsoluteNormal(const fs::path& path) {
  return fs::absolute(path).lexically_normal().string();
}

std::string UnreadableReason(const char* side, const std::string& path) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (error && error != std::errc::no_such_file_or_directory) {
    return fmt::format("{} image {} cannot be read: {}", side, path, error.message());
  }
  if (!fs::exists(status)) return fmt::format("missing {} image {}", side, path);
  if (!fs::is_regular_file(status)) return fmt::format("{} image {} is not a file", side, path);
  if (::access(path.c_str(), R_OK) != 0) {
    return fmt::format("{} image {} cannot be read: {}", side, path, std::strerror(errno));
  }
  return {};
}

std::string CheckImagesReadable(const ManifestPair& pair) {
  for (const auto& [side, path] :
       {std::pair{"left", &pair.left_path}, std::pair{"right", &pair.right_path}}) {
    const std::string reason = UnreadableReason(side, *path);
    if (!reason.empty()) return reason;
  }
  if (pair.left_path == pair.right_path) {
    return fmt::format("left and right are the same file {}", pair.left_path);
  }
  return {};
}

ManifestLine MakeLine(int line_number, std::string text, std::optional<ManifestPair> pair,
                      std::string error) {
  ManifestLine line;
  line.line_number = line_number;
  line.text = EscapeText(text);
  line.pair = std::move(pair);
  line.error = std::move(error);
  return line;
}

ManifestLine ScannedLine(ManifestPair pair) {
  const std::string unsafe = UnsafeNameReason(pair.sequence);
  std::string error = unsafe.empty() ? CheckImagesReadable(pair)
                                     : fmt::format("{}: the name cannot be a folder name: {}",
                                                   pair.left_path, unsafe);
  std::string name = pair.sequence;
  return MakeLine(0, std::move(name), std::move(pair), std::move(error));
}

ManifestLine BadScannedLine(ManifestPair pair, std::string error) {
  std::string name = pair.sequence;
  return MakeLine(0, std::move(name), std::move(pair), std::move(error));
}

std::string ListingSha256(const std::vector<ManifestLine>& lines) {
  std::string listing;
  for (const ManifestLine& line : lines) {
    if (line.good()) {
      listing += fmt::format("{},{},{}\n", line.pair->sequence, line.pair->left_path,
                             line.pair->right_path);
    } else {
      listing += line.error + "\n";
    }
  }
  return Sha256Hex(listing);
}

}  // namespace depth_hints
