#include "eval/disparity_ground_truth.h"

#include "eval/ground_truth_error.h"
#include "image/disparity_file.h"
#include "image/image_io.h"

namespace depth_hints {
namespace {

// What `read` returns; its ImageError as a GroundTruthError with the same message.
template <typename Read>
cv::Mat AsGroundTruth(Read&& read) {
  try {
    return read();
  } catch (const ImageError& error) {
    throw GroundTruthError(error.what());
  }
}

}  // namespace

cv::Mat ReadKitti16BitPng(const std::string& path) {
  return AsGroundTruth([&] { return ReadKitti16BitMap(path); });
}

cv::Mat ReadPfm(const std::string& path) {
  return AsGroundTruth([&] { return ReadPfmValues(path); });
}

cv::Mat ReadPfmDisparity(const std::string& path) {
  return AsGroundTruth([&] { return ReadPfmDisparityMap(path); });
}

cv::Mat ReadScaledPngDisparity(const std::string& path, double scale) {
  return AsGroundTruth([&] { return ReadScaledPngMap(path, scale); });
}

}  // namespace depth_hints
