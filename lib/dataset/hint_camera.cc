#include "dataset/hint_camera.h"

#include <cstring>

namespace depth_hints {
namespace {

// float32 bits of np.linalg.pinv(K)[:3, :3] for K = HintCamera::Reference(1024, 320), from
// numpy 1.24 with netlib LAPACK (../shared/reference_hints/README.md section 1.8), row-major.
constexpr uint32_t kPinvBits1024x320[9] = {0x3adcb08e, 0x2e000000, 0xbf5cb08e,  //
                                           0xad800000, 0x3ad55556, 0xbe855556,  //
                                           0xaf000000, 0xad800000, 0x3f800000};

bool HasKnownPinv(const HintCamera& camera) {
  const HintCamera reference = HintCamera::Reference(1024, 320);
  return camera.width == reference.width && camera.height == reference.height &&
         camera.fx == reference.fx && camera.fy == reference.fy && camera.cx == reference.cx &&
         camera.cy == reference.cy;
}

}  // namespace

HintCamera HintCamera::Reference(int width, int height) {
  HintCamera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = 0.58f * static_cast<float>(width);
  camera.fy = 1.92f * static_cast<float>(height);
  camera.cx = 0.5f * static_cast<float>(width);
  camera.cy = 0.5f * static_cast<float>(height);
  camera.baseline = 0.1f;
  return camera;
}

float HintCamera::DepthFromRawDisparity(int16_t raw_disparity) const {
  const float disparity = static_cast<float>(raw_disparity) / static_cast<float>(kDisparityScale);
  const float numerator = fx * baseline;
  const float valid = raw_disparity > 0 ? 1.f : 0.f;
  return numerator / (disparity + 1e-7f) * valid;
}

std::array<float, 9> HintCamera::InverseIntrinsics() const {
  const double fx64 = fx, fy64 = fy;
  return {static_cast<float>(1.0 / fx64),
          0.f,
          static_cast<float>(-cx / fx64),
          0.f,
          static_cast<float>(1.0 / fy64),
          static_cast<float>(-cy / fy64),
          0.f,
          0.f,
          1.f};
}

std::array<float, 9> HintCamera::WarpInverseIntrinsics() const {
  if (!HasKnownPinv(*this)) return InverseIntrinsics();
  std::array<float, 9> inverse{};
  for (size_t i = 0; i < inverse.size(); ++i) {
    std::memcpy(&inverse[i], &kPinvBits1024x320[i], sizeof(float));
  }
  return inverse;
}

const char* HintCamera::WarpInverseIntrinsicsName() const {
  return HasKnownPinv(*this) ? "numpy-pinv-1024x320" : "exact";
}

}  // namespace depth_hints
