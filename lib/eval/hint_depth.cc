#include "eval/hint_depth.h"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include "dataset/input_text.h"
#include "eval/ground_truth_error.h"
#include "image/image_io.h"
#include "image/npy_image.h"

namespace depth_hints {

cv::Mat DisparityAtSize(const cv::Mat& raw_disparity, cv::Size size) {
  CV_Assert(raw_disparity.type() == CV_16SC1);
  const float scale = static_cast<float>(size.width) / static_cast<float>(raw_disparity.cols);
  cv::Mat disparity(raw_disparity.size(), CV_32FC1);
  for (int y = 0; y < raw_disparity.rows; ++y) {
    const int16_t* in = raw_disparity.ptr<int16_t>(y);
    float* out = disparity.ptr<float>(y);
    for (int x = 0; x < raw_disparity.cols; ++x) {
      out[x] =
          in[x] > 0 ? static_cast<float>(in[x]) / static_cast<float>(kDisparityScale) * scale : 0.f;
    }
  }
  if (size == disparity.size()) return disparity;
  cv::Mat resized;
  cv::resize(disparity, resized, size, 0, 0, cv::INTER_NEAREST);
  return resized;
}

double MetricScaleOfHintDepth(const HintCamera& camera, int source_width, double focal_baseline) {
  return focal_baseline * camera.width /
         (static_cast<double>(source_width) * camera.fx * camera.baseline);
}

std::string ReferenceHintPath(const std::string& dir, const ImageId& id) {
  return fmt::format("{}/{}/{}/{}.npy", dir, id.sequence, CameraFolder(id.side),
                     FrameFileStem(id.frame));
}

cv::Mat ReadReferenceHint(const std::string& path) {
  try {
    return ReadFloatNpyImage(path, "reference hint");
  } catch (const ImageError& error) {
    throw GroundTruthError(error.what());
  }
}

}  // namespace depth_hints
