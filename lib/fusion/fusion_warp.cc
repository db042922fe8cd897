#include "fusion/fusion_warp.h"

#include <algorithm>
#include <cstdint>

// The same float32 recipe as fusion_kernels.cc (-ffp-contract=off).

namespace depth_hints::fusion_internal {

void ToUnitPlanes(const fusion_kernels::Kernels& kernels, const cv::Mat& rgb,
                  PaddedPlanes* planes) {
  planes->Resize(rgb.cols, rgb.rows);
  for (int y = 0; y < rgb.rows; ++y) {
    float* const out[3] = {planes->Row(0, y), planes->Row(1, y), planes->Row(2, y)};
    kernels.unit_row(rgb.ptr<uint8_t>(y), rgb.cols, out);
  }
  planes->ReflectBorder();
}

void ComputeBaseStatistics(const fusion_kernels::Kernels& kernels, const PaddedPlanes& base,
                           int width, int height, BaseStatistics* out) {
  BaseStatistics& stats = *out;
  for (int c = 0; c < 3; ++c) {
    stats.mean[c].create(height, width, CV_32F);
    stats.variance[c].create(height, width, CV_32F);
  }
  const fusion_kernels::Planes planes = base.View();
  for (int y = 0; y < height; ++y) {
    float* const mean[3] = {stats.mean[0].ptr<float>(y), stats.mean[1].ptr<float>(y),
                            stats.mean[2].ptr<float>(y)};
    float* const variance[3] = {stats.variance[0].ptr<float>(y), stats.variance[1].ptr<float>(y),
                                stats.variance[2].ptr<float>(y)};
    kernels.base_statistics_row(planes, y, width, mean, variance);
  }
}

void UpdatePixelRays(const std::array<float, 9>& inv_k, int width, int height, PixelRays* out) {
  PixelRays& rays = *out;
  if (rays.x.cols == width && rays.x.rows == height && rays.inverse_intrinsics == inv_k) return;
  rays.inverse_intrinsics = inv_k;
  cv::Mat* outputs[3] = {&rays.x, &rays.y, &rays.z};
  for (int r = 0; r < 3; ++r) {
    const float a = inv_k[3 * r], b = inv_k[3 * r + 1], c = inv_k[3 * r + 2];
    outputs[r]->create(height, width, CV_32F);
    for (int y = 0; y < height; ++y) {
      float* out = outputs[r]->ptr<float>(y);
      const float fy = static_cast<float>(y);
      for (int x = 0; x < width; ++x) {
        out[x] = (a * static_cast<float>(x) + b * fy) + c * 1.f;
      }
    }
  }
}

fusion_kernels::WarpGeometry WarpGeometryOf(const HintCamera& camera, Side side) {
  const float t = (side == Side::kLeft ? -1.f : 1.f) * camera.baseline;
  return {camera.width,
          camera.height,
          camera.fx * camera.baseline,
          {camera.fx, 0.f, camera.cx, camera.fx * t,  //
           0.f, camera.fy, camera.cy, 0.f,            //
           0.f, 0.f, 1.f, 0.f}};
}

void Warp(const fusion_kernels::Kernels& kernels, const fusion_kernels::WarpGeometry& geometry,
          const PixelRays& rays, const PaddedPlanes& lookup, const cv::Mat& disparity,
          const cv::Mat* previous_disparity, std::vector<float>& sample_x,
          std::vector<float>& sample_y, PaddedPlanes* warped) {
  const fusion_kernels::Planes lookup_planes = lookup.View();
  for (int y = 0; y < geometry.height; ++y) {
    const int16_t* previous_raw =
        previous_disparity != nullptr ? previous_disparity->ptr<int16_t>(y) : nullptr;
    float* const out[3] = {warped->Row(0, y), warped->Row(1, y), warped->Row(2, y)};
    kernels.warp_row(geometry, lookup_planes, disparity.ptr<int16_t>(y), previous_raw,
                     rays.x.ptr<float>(y), rays.y.ptr<float>(y), rays.z.ptr<float>(y),
                     sample_x.data(), sample_y.data(), out);
  }
  warped->ReflectBorder();
}

void PhotometricLossRow(const fusion_kernels::Kernels& kernels, const PaddedPlanes& warped,
                        const PaddedPlanes& base, const BaseStatistics& stats, int y, int begin,
                        int end, int width, std::vector<float>& scratch, float* loss) {
  const float* const mean[3] = {stats.mean[0].ptr<float>(y), stats.mean[1].ptr<float>(y),
                                stats.mean[2].ptr<float>(y)};
  const float* const variance[3] = {stats.variance[0].ptr<float>(y),
                                    stats.variance[1].ptr<float>(y),
                                    stats.variance[2].ptr<float>(y)};
  kernels.loss_row(warped.View(), base.View(), mean, variance, y, begin, end, width, scratch.data(),
                   loss);
}

namespace {

// differs[x] |= a[x] != b[x]; out of line so that it vectorises (uint8_t may alias anything).
__attribute__((noinline)) void MarkDifferences(const int16_t* __restrict a,
                                               const int16_t* __restrict b, int width,
                                               uint8_t* __restrict differs) {
  for (int x = 0; x < width; ++x) differs[x] |= static_cast<uint8_t>(a[x] != b[x]);
}

}  // namespace

void SpansThatDiffer(const cv::Mat& disparity, const cv::Mat& previous, int y,
                     std::vector<uint8_t>& column_differs, std::vector<Span>* spans) {
  constexpr int kBlock = 16;
  const int width = disparity.cols;
  const int first_row = std::max(y - 1, 0), last_row = std::min(y + 1, disparity.rows - 1);
  std::fill(column_differs.begin(), column_differs.end(), 0);
  for (int r = first_row; r <= last_row; ++r) {
    MarkDifferences(disparity.ptr<int16_t>(r), previous.ptr<int16_t>(r), width,
                    column_differs.data());
  }
  spans->clear();
  for (int begin = 0; begin < width; begin += kBlock) {
    const int end = std::min(begin + kBlock, width);
    const auto window_begin = column_differs.begin() + std::max(begin - 1, 0);
    const auto window_end = column_differs.begin() + std::min(end + 1, width);
    if (std::find(window_begin, window_end, 1) == window_end) continue;
    if (!spans->empty() && spans->back().second == begin) {
      spans->back().second = end;
    } else {
      spans->push_back({begin, end});
    }
  }
}

}  // namespace depth_hints::fusion_internal
