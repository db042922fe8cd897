#include "image/image_io.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <zlib.h>
#include <jpeglib.h>

#include <cerrno>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string_view>
#include <vector>

namespace depth_hints {
namespace {

using Bytes = std::vector<uint8_t>;
using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

[[noreturn]] void Fail(const std::string& path, const std::string& problem) {
  throw ImageError(path + ": " + problem);
}

uint32_t BigEndian32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | p[3];
}

bool IsPng(const Bytes& b) {
  static const uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  return b.size() >= 8 && std::memcmp(b.data(), kSignature, 8) == 0;
}

// The PNG signature and IHDR chunk (length, type, 13 bytes, CRC), which a tEXt chunk follows.
constexpr size_t kPngHeaderBytes = 8 + 4 + 4 + 13 + 4;

void AppendBigEndian32(uint32_t value, Bytes* out) {
  for (int shift = 24; shift >= 0; shift -= 8) out->push_back(static_cast<uint8_t>(value >> shift));
}

// A tEXt chunk "keyword\0text" with its CRC (of type and data, zlib's crc32 as PNG defines).
Bytes PngTextChunk(const std::string& keyword, const std::string& text) {
  Bytes body = {'t', 'E', 'X', 't'};
  body.insert(body.end(), keyword.begin(), keyword.end());
  body.push_back(0);
  body.insert(body.end(), text.begin(), text.end());
  Bytes chunk;
  AppendBigEndian32(static_cast<uint32_t>(body.size() - 4), &chunk);
  chunk.insert(chunk.end(), body.begin(), body.end());
  AppendBigEndian32(static_cast<uint32_t>(crc32(0, body.data(), static_cast<uInt>(body.size()))),
                    &chunk);
  return chunk;
}

std::string_view AsText(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

bool IsJpeg(const Bytes& b) {
  return b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF;
}

Bytes ReadFileBytes(const std::string& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (status.type() == std::filesystem::file_type::not_found) Fail(path, "no such file");
  if (error) Fail(path, "cannot access: " + error.message());
  if (std::filesystem::is_directory(status)) Fail(path, "is a directory, not an image file");
  if (!std::filesystem::is_regular_file(status)) Fail(path, "is not a regular file");

  File file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) Fail(path, std::string("cannot open for reading: ") + std::strerror(errno));
  // The signature first: a large file that is no image is not read whole.
  Bytes bytes(8);
  bytes.resize(std::fread(bytes.data(), 1, bytes.size(), file.get()));
  if (std::ferror(file.get())) Fail(path, std::string("read error: ") + std::strerror(errno));
  if (bytes.empty()) Fail(path, "file is empty");
  if (!IsPng(bytes) && !IsJpeg(bytes)) Fail(path, "not a PNG or JPEG image");
  const auto size = std::filesystem::file_size(path, error);
  if (!error && size > static_cast<uintmax_t>(kMaxImageFileBytes)) {
    Fail(path, fmt::format("the file is {} bytes, more than the {} bytes an image may have", size,
                           kMaxImageFileBytes));
  }
  uint8_t buffer[1 << 16];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), file.get())) > 0) {
    if (bytes.size() + n > static_cast<size_t>(kMaxImageFileBytes)) {
      Fail(path,
           fmt::format("the file is more than the {} bytes an image may have", kMaxImageFileBytes));
    }
    bytes.insert(bytes.end(), buffer, buffer + n);
  }
  if (std::ferror(file.get())) Fail(path, std::string("read error: ") + std::strerror(errno));
  return bytes;
}

// Fails unless the size an image's header declares is within the limits: checked before the
// decoder allocates the image.
void CheckDeclaredSize(const std::string& path, const char* format, uint32_t width,
                       uint32_t height) {
  if (!WithinImageLimits(width, height)) {
    Fail(path, fmt::format("the {} header declares {}x{} pixels; at most {} px a side and {} px in "
                           "all are read (this limit guards against decompression bombs)",
                           format, width, height, kMaxImageSide, kMaxImagePixels));
  }
}

// Walks the PNG's chunks; a file whose chunks stop before IEND was cut short.
void CheckPngStructure(const std::string& path, const Bytes& b) {
  size_t pos = 8;
  bool first = true;
  while (pos + 8 <= b.size()) {
    const uint32_t length = BigEndian32(&b[pos]);
    const uint8_t* type = &b[pos + 4];
    if (length > 0x7FFFFFFFu) Fail(path, "corrupt PNG (bad chunk length)");
    if (pos + 12 + length > b.size()) break;
    if (first) {
      if (std::memcmp(type, "IHDR", 4) != 0 || length < 13) {
        Fail(path, "corrupt PNG (no IHDR chunk)");
      }
      CheckDeclaredSize(path, "PNG", BigEndian32(&b[pos + 8]), BigEndian32(&b[pos + 12]));
      const int bit_depth = b[pos + 8 + 8];
      if (bit_depth > 8) {
        Fail(path, std::to_string(bit_depth) + "-bit PNG is not supported (only 8-bit)");
      }
      first = false;
    }
    if (std::memcmp(type, "IEND", 4) == 0) return;
    pos += 12 + length;
  }
  Fail(path, "truncated PNG (file ends before the IEND chunk)");
}

// Walks the JPEG's marker segments as a decoder would (entropy-coded data never holds a
// marker other than RSTn), so an EOI inside an embedded thumbnail is not mistaken for the end.
void CheckJpegStructure(const std::string& path, const Bytes& b) {
  const size_t n = b.size();
  size_t pos = 2;
  while (pos < n) {
    const auto* ff = static_cast<const uint8_t*>(std::memchr(&b[pos], 0xFF, n - pos));
    if (ff == nullptr) break;
    pos = static_cast<size_t>(ff - b.data());
    if (pos + 1 >= n) break;
    const uint8_t marker = b[pos + 1];
    if (marker == 0xD9) return;
    const bool standalone =
        marker == 0x00 || marker == 0x01 || marker == 0xFF || (marker >= 0xD0 && marker <= 0xD8);
    if (standalone) {
      pos += 1;
      continue;
    }
    if (pos + 4 > n) break;
    const size_t length = (size_t{b[pos + 2]} << 8) | b[pos + 3];
    if (length < 2) Fail(path, "corrupt JPEG (bad segment length)");
    const bool start_of_frame =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (start_of_frame && pos + 9 <= n) {
      CheckDeclaredSize(path, "JPEG", (uint32_t{b[pos + 7]} << 8) | b[pos + 8],
                        (uint32_t{b[pos + 5]} << 8) | b[pos + 6]);
    }
    if (start_of_frame && pos + 10 <= n && b[pos + 9] == 4) {
      Fail(path, "4-channel (CMYK/YCCK) JPEG is not supported");
    }
    pos += 2 + length;
  }
  Fail(path, "truncated JPEG (file ends before the end-of-image marker)");
}

// libjpeg's error handler: the text of the first error or warning, then back to setjmp.
struct JpegErrors {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void StopOnJpegError(j_common_ptr decoder) {
  auto* errors = reinterpret_cast<JpegErrors*>(decoder->err);
  (*decoder->err->format_message)(decoder, errors->message);
  std::longjmp(errors->jump, 1);
}

// Every libjpeg warning is a guess about damaged data ("premature end of data segment": the
// rest of the image made up as gray), which OpenCV would print without the file's name and
// accept; here it fails the image.
void StopOnJpegWarning(j_common_ptr decoder, int level) {
  if (level < 0) StopOnJpegError(decoder);
}

// Decodes the entropy-coded data (not the pixels) of a JPEG whose markers are whole, so that
// data cut short inside a scan is found even when an end-of-image marker follows it.
void CheckJpegData(const std::string& path, const Bytes& b) {
  jpeg_decompress_struct decoder{};
  JpegErrors errors{};
  decoder.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = StopOnJpegError;
  errors.manager.emit_message = StopOnJpegWarning;
  if (setjmp(errors.jump) != 0) {
    jpeg_destroy_decompress(&decoder);
    Fail(path, std::string("corrupt JPEG (") + errors.message + ")");
  }
  jpeg_create_decompress(&decoder);
  jpeg_mem_src(&decoder, b.data(), static_cast<unsigned long>(b.size()));
  jpeg_read_header(&decoder, TRUE);
  jpeg_read_coefficients(&decoder);
  jpeg_finish_decompress(&decoder);
  jpeg_destroy_decompress(&decoder);
}

}  // namespace

cv::Mat ReadRgbImage(const std::string& path) {
  const Bytes bytes = ReadFileBytes(path);
  const char* format = "";
  if (IsPng(bytes)) {
    format = "PNG";
    CheckPngStructure(path, bytes);
  } else if (IsJpeg(bytes)) {
    format = "JPEG";
    CheckJpegStructure(path, bytes);
    CheckJpegData(path, bytes);
  } else {
    Fail(path, "not a PNG or JPEG image");
  }
  cv::Mat bgr;
  try {
    bgr = cv::imdecode(bytes, cv::IMREAD_COLOR | cv::IMREAD_IGNORE_ORIENTATION);
  } catch (const cv::Exception& e) {
    Fail(path, std::string("corrupt ") + format + " (" + e.what() + ")");
  }
  if (bgr.empty()) Fail(path, std::string("corrupt ") + format + " (the decoder failed)");
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

void WritePng(const std::string& path, const cv::Mat& image, const OutputRule& rule) {
  if (image.empty()) Fail(path, "cannot write: the image is empty");
  Bytes png;
  try {
    if (!cv::imencode(".png", image, png)) Fail(path, "cannot write: PNG encoding failed");
  } catch (const cv::Exception& e) {
    Fail(path, std::string("cannot write: PNG encoding failed (") + e.msg + ")");
  }
  OutputFile file(path, WithPngIdentity(rule));
  const Bytes job_chunk = rule.job.empty() ? Bytes{} : PngTextChunk(kPngJobKeyword, rule.job);
  file.Write(AsText(png.data(), kPngHeaderBytes));
  file.Write(AsText(job_chunk.data(), job_chunk.size()));
  file.Write(AsText(png.data() + kPngHeaderBytes, png.size() - kPngHeaderBytes));
  file.Commit();
}

OutputRule WithPngIdentity(OutputRule rule) {
  if (!rule.made_for_job) {
    rule.made_for_job = [job = rule.job](const std::string& existing) {
      return !job.empty() && PngJob(existing) == job;
    };
  }
  return rule;
}

std::optional<std::string> PngJob(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  File file(fdopen(fd, "rb"), &std::fclose);
  if (!file) {
    close(fd);
    return std::nullopt;
  }
  Bytes signature(8);
  if (std::fread(signature.data(), 1, 8, file.get()) != 8 || !IsPng(signature)) return {};
  // Chunks up to the image data: length, type, data, CRC.
  const std::string keyword = std::string(kPngJobKeyword) + '\0';
  constexpr uint32_t kMaxTextChunk = 1 << 16;
  for (;;) {
    uint8_t head[8];
    if (std::fread(head, 1, 8, file.get()) != 8) return std::nullopt;
    const uint32_t length = BigEndian32(head);
    const std::string type(reinterpret_cast<const char*>(head + 4), 4);
    if (type == "IDAT" || type == "IEND") return std::nullopt;
    if (type == "tEXt" && length <= kMaxTextChunk) {
      std::string data(length, '\0');
      if (std::fread(data.data(), 1, length, file.get()) != length) return std::nullopt;
      if (data.compare(0, keyword.size(), keyword) == 0) return data.substr(keyword.size());
      if (std::fseek(file.get(), 4, SEEK_CUR) != 0) return std::nullopt;
    } else if (std::fseek(file.get(), static_cast<long>(length) + 4, SEEK_CUR) != 0) {
      return std::nullopt;
    }
  }
}

void WriteRgbPng(const std::string& path, const cv::Mat& rgb, const OutputRule& rule) {
  if (rgb.empty() || rgb.type() != CV_8UC3) {
    Fail(path, "cannot write: the image is not a non-empty 8-bit 3-channel image");
  }
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  WritePng(path, bgr, rule);
}

}  // namespace depth_hints
