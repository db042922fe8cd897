#include "pipeline/extra_candidate.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "dataset/hint_camera.h"
#include "image/disparity_file.h"
#include "image/image_io.h"
#include "image/stereo_pair.h"

namespace depth_hints {

std::string ExtraCandidatePath(const std::string& dir, const ImageId& id) {
  const std::filesystem::path stem =
      std::filesystem::path(dir) / id.sequence / CameraFolder(id.side) / FrameFileStem(id.frame);
  std::string found;
  for (const char* extension : kDisparityFileExtensions) {
    const std::string path = stem.string() + extension;
    std::error_code error;
    if (!std::filesystem::exists(path, error)) continue;
    if (!found.empty()) {
      throw InputError(fmt::format(
          "extra candidates {} and {} are both there: which one is meant cannot be told", found,
          path));
    }
    found = path;
  }
  if (found.empty()) {
    throw InputError(fmt::format("missing extra candidate {}.png (nor .npy, .pfm)", stem.string()));
  }
  return found;
}

cv::Mat ExtraCandidateDisparity(const std::string& path, cv::Size hint_size) {
  cv::Mat disparity;
  try {
    disparity = ReadDisparityFile(path);
  } catch (const ImageError& error) {
    throw InputError(error.what());
  }
  const double scale = static_cast<double>(hint_size.width) / disparity.cols * kDisparityScale;
  if (disparity.size() != hint_size) {
    cv::Mat resized;
    cv::resize(disparity, resized, hint_size, 0, 0, cv::INTER_NEAREST);
    disparity = resized;
  }
  cv::Mat raw(hint_size, CV_16SC1);
  for (int y = 0; y < raw.rows; ++y) {
    const float* in = disparity.ptr<float>(y);
    int16_t* out = raw.ptr<int16_t>(y);
    for (int x = 0; x < raw.cols; ++x) {
      const double value = std::round(in[x] * scale);
      if (value > std::numeric_limits<int16_t>::max()) {
        throw InputError(fmt::format(
            "{}: disparity {} px at ({}, {}) is {} px at the hint size, beyond the {} px a hint "
            "holds",
            path, in[x], x, y, value / kDisparityScale,
            std::numeric_limits<int16_t>::max() / kDisparityScale));
      }
      out[x] = static_cast<int16_t>(value);
    }
  }
  return raw;
}

}  // namespace depth_hints
