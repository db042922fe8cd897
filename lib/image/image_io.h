// Reading and writing 8-bit RGB images with the pixels Pillow would give.
// Reentrant: any number of threads may read and write (different) files at once.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "util/output_file.h"

namespace depth_hints {

// The largest image this tool reads or makes hints of: kMaxImageSide pixels a side and
// kMaxImagePixels in all (150 MB as RGB). A header declaring more is refused before decoding.
inline constexpr int kMaxImageSide = 20000;
inline constexpr int64_t kMaxImagePixels = 50'000'000;
// Largest image file read (its signature is checked before the rest is read).
inline constexpr int64_t kMaxImageFileBytes = int64_t{1} << 30;

// Whether a width x height image is within the limits above.
inline bool WithinImageLimits(int64_t width, int64_t height) {
  return width > 0 && height > 0 && width <= kMaxImageSide && height <= kMaxImageSide &&
         width * height <= kMaxImagePixels;
}

// An image file that cannot be read or written; what() names the file and the problem.
class ImageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Decodes a PNG or JPEG file to CV_8UC3 in RGB order, pixel-identical to Pillow's
// Image.open(path).convert('RGB') (EXIF orientation ignored; gray, palette and alpha PNGs come
// back as 3-channel RGB, alpha dropped). Throws ImageError if the file is missing, unreadable,
// empty, not PNG/JPEG, truncated or corrupt, or is a 16-bit PNG (rejected, not converted).
cv::Mat ReadRgbImage(const std::string& path);

// Writes an image as OpenCV's imwrite would (3 channels in BGR order, 1 channel gray, 8 or 16
// bits) as a PNG, under the output rule (WithPngIdentity): rule.job is recorded in a tEXt chunk
// after IHDR (kPngJobKeyword), and an existing PNG recording the same job counts as this job's.
// Throws ImageError (bad image) or OutputError naming the path.
void WritePng(const std::string& path, const cv::Mat& image, const OutputRule& rule);

// Writes a CV_8UC3 RGB image as an 8-bit RGB PNG (WritePng). Throws ImageError naming the path if
// the image is not non-empty CV_8UC3, OutputError if the file cannot be written.
void WriteRgbPng(const std::string& path, const cv::Mat& rgb, const OutputRule& rule = {});

// `rule`, its made_for_job (when unset) "the PNG there records rule.job" (PngJob): what WritePng
// checks, for a check before the work.
OutputRule WithPngIdentity(OutputRule rule);

// The keyword of the tEXt chunk holding the job that wrote a PNG.
inline constexpr char kPngJobKeyword[] = "depth-hints-job";
// The job recorded in the PNG at `path` (not followed when a symbolic link), if any.
std::optional<std::string> PngJob(const std::string& path);

}  // namespace depth_hints
