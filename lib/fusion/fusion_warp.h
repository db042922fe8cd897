// The warp and loss steps of the fusion (fusion.cc): the images as padded float planes, the base
// image's statistics, the camera rays, the warp of one candidate and its loss row, and the spans
// of a row where a candidate's loss can differ from its predecessor's. For fusion.cc only.
// Each call uses only its arguments; a PaddedPlanes belongs to one FusionWorkspace (one thread).
#pragma once

#include <array>
#include <cstddef>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "dataset/hint_camera.h"
#include "dataset/image_id.h"
#include "fusion/fusion_kernels.h"

namespace depth_hints::fusion_internal {

// Three float planes of an image with a one-pixel reflect-101 border; Row(c, y) points at
// column 0 of row y, for y in [-1, height].
class PaddedPlanes {
 public:
  // Keeps the allocation when the size is unchanged.
  void Resize(int width, int height) {
    width_ = width;
    height_ = height;
    stride_ = width + 2;
    for (auto& plane : planes_) plane.resize(static_cast<size_t>(stride_) * (height + 2));
  }
  float* Row(int channel, int y) {
    return planes_[channel].data() + static_cast<size_t>(y + 1) * stride_ + 1;
  }
  const float* Row(int channel, int y) const {
    return planes_[channel].data() + static_cast<size_t>(y + 1) * stride_ + 1;
  }
  fusion_kernels::Planes View() const { return {{Row(0, 0), Row(1, 0), Row(2, 0)}, stride_}; }
  // Fills the border from the interior, mirroring about the edge pixel (ReflectionPad2d(1)).
  void ReflectBorder() {
    for (int c = 0; c < 3; ++c) {
      for (int y = 0; y < height_; ++y) {
        float* row = Row(c, y);
        row[-1] = row[width_ > 1 ? 1 : 0];
        row[width_] = row[width_ > 1 ? width_ - 2 : 0];
      }
      const int above = height_ > 1 ? 1 : 0;
      const int below = height_ > 1 ? height_ - 2 : 0;
      std::copy_n(Row(c, above) - 1, stride_, Row(c, -1) - 1);
      std::copy_n(Row(c, below) - 1, stride_, Row(c, height_) - 1);
    }
  }

 private:
  int width_ = 0, height_ = 0, stride_ = 2;
  std::array<std::vector<float>, 3> planes_;
};

// RGB uint8 -> three planes of value / 255 (ToTensor).
void ToUnitPlanes(const fusion_kernels::Kernels& kernels, const cv::Mat& rgb, PaddedPlanes* planes);

// Per-pixel statistics of the base image that every candidate's SSIM reuses.
struct BaseStatistics {
  std::array<cv::Mat, 3> mean;      // mu_y
  std::array<cv::Mat, 3> variance;  // sigma_y = box(y*y) - mu_y^2
};

void ComputeBaseStatistics(const fusion_kernels::Kernels& kernels, const PaddedPlanes& base,
                           int width, int height, BaseStatistics* out);

// The camera ray [x, y, 1] -> invK [x, y, 1] of every pixel (BackprojectDepth before depth).
struct PixelRays {
  cv::Mat x, y, z;                            // CV_32F each
  std::array<float, 9> inverse_intrinsics{};  // what they were computed for
};

// Recomputes only when the size or the intrinsics changed.
void UpdatePixelRays(const std::array<float, 9>& inv_k, int width, int height, PixelRays* out);

// The warp's geometry: P = (K T)[:3] (row-major 3x4) for the stereo transform T = translation
// (t, 0, 0), and the depth of a disparity, fx * baseline / d.
fusion_kernels::WarpGeometry WarpGeometryOf(const HintCamera& camera, Side side);

// Warps the lookup image into the base view with one candidate's disparity: the reference's
// backproject -> project -> normalise -> grid_sample(bilinear, border, align_corners=True).
// `sample_x` and `sample_y` are scratch rows of width floats. With `previous_disparity`,
// `warped` must hold the warp of that disparity: only blocks where the disparity differs are
// warped again (the warp depends only on the pixel and its disparity).
void Warp(const fusion_kernels::Kernels& kernels, const fusion_kernels::WarpGeometry& geometry,
          const PixelRays& rays, const PaddedPlanes& lookup, const cv::Mat& disparity,
          const cv::Mat* previous_disparity, std::vector<float>& sample_x,
          std::vector<float>& sample_y, PaddedPlanes* warped);

// loss[x] for x in [begin, end) of row y (fusion_kernels::Kernels::loss_row); `scratch` holds
// 6 * width floats.
void PhotometricLossRow(const fusion_kernels::Kernels& kernels, const PaddedPlanes& warped,
                        const PaddedPlanes& base, const BaseStatistics& stats, int y, int begin,
                        int end, int width, std::vector<float>& scratch, float* loss);

using Span = std::pair<int, int>;  // [begin, end) of a row

// The spans of row y where a candidate's loss can differ from the previous candidate's: blocks
// of pixels whose 3x3 windows (reflect-101) hold a different disparity somewhere. Elsewhere the
// two losses are equal (the warp depends only on the pixel and its disparity), so the later
// candidate cannot win there and its loss need not be computed.
void SpansThatDiffer(const cv::Mat& disparity, const cv::Mat& previous, int y,
                     std::vector<uint8_t>& column_differs, std::vector<Span>* spans);

}  // namespace depth_hints::fusion_internal
