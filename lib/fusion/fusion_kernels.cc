// The fusion's per-row arithmetic, compiled once per instruction set: DEPTH_HINTS_FUSION_ISA
// names the namespace (baseline or avx2) and the build adds -mavx2 -mfma for the second copy.
//
// Every operation is one float32 operation of the reference, in its order, on every copy: the
// build uses -ffp-contract=off, so the compiler fuses nothing by itself, and __builtin_fmaf
// stands where the reference's grid_sample fuses. The baseline copy calls libm's fmaf, the AVX2
// copy has the FMA instruction; both round the exact a*b+c once, so the bits are the same (the
// AVX2 copy only runs more lanes at a time). This file must not instantiate a template or an
// inline function that other files also use: the linker could then pick its AVX2 copy for
// baseline code. It therefore uses only plain loops, its own internal helpers and compiler
// builtins; only kKernels leaves it.
#include "fusion/fusion_kernels.h"

namespace depth_hints::fusion_kernels::DEPTH_HINTS_FUSION_ISA {
namespace {

constexpr float kSsimC1 = static_cast<float>(0.01 * 0.01);
constexpr float kSsimC2 = static_cast<float>(0.03 * 0.03);
constexpr float kProjectionEps = 1e-7f;
constexpr int kDisparityScale = 16;  // raw disparities are 1/16 px

inline const float* Row(const Planes& planes, int channel, int y) {
  return planes.origin[channel] + y * planes.stride;
}

__attribute__((noinline)) void UnitRow(const uint8_t* __restrict rgb, int width,
                                       float* __restrict red, float* __restrict green,
                                       float* __restrict blue) {
  for (int x = 0; x < width; ++x) {
    red[x] = static_cast<float>(rgb[3 * x]) / 255.f;
    green[x] = static_cast<float>(rgb[3 * x + 1]) / 255.f;
    blue[x] = static_cast<float>(rgb[3 * x + 2]) / 255.f;
  }
}

void UnitRowOfPlanes(const uint8_t* rgb, int width, float* const out[3]) {
  UnitRow(rgb, width, out[0], out[1], out[2]);
}

// Mean of the 3x3 window at (x, y), summed in row-major order as AvgPool2d does.
inline float BoxMean(const float* above, const float* centre, const float* below, int x) {
  float sum = 0.f;
  sum += above[x - 1];
  sum += above[x];
  sum += above[x + 1];
  sum += centre[x - 1];
  sum += centre[x];
  sum += centre[x + 1];
  sum += below[x - 1];
  sum += below[x];
  sum += below[x + 1];
  return sum / 9.f;
}

inline float BoxMeanOfProducts(const float* a_above, const float* a_centre, const float* a_below,
                               const float* b_above, const float* b_centre, const float* b_below,
                               int x) {
  float sum = 0.f;
  sum += a_above[x - 1] * b_above[x - 1];
  sum += a_above[x] * b_above[x];
  sum += a_above[x + 1] * b_above[x + 1];
  sum += a_centre[x - 1] * b_centre[x - 1];
  sum += a_centre[x] * b_centre[x];
  sum += a_centre[x + 1] * b_centre[x + 1];
  sum += a_below[x - 1] * b_below[x - 1];
  sum += a_below[x] * b_below[x];
  sum += a_below[x + 1] * b_below[x + 1];
  return sum / 9.f;
}

// Kept out of line so that the compiler vectorises it with the restrict guarantees intact.
__attribute__((noinline)) void BaseStatisticsChannel(const float* __restrict above,
                                                     const float* __restrict centre,
                                                     const float* __restrict below, int width,
                                                     float* __restrict mean,
                                                     float* __restrict variance) {
  for (int x = 0; x < width; ++x) {
    const float mu = BoxMean(above, centre, below, x);
    mean[x] = mu;
    variance[x] = BoxMeanOfProducts(above, centre, below, above, centre, below, x) - mu * mu;
  }
}

void BaseStatisticsRow(const Planes& base, int y, int width, float* const mean[3],
                       float* const variance[3]) {
  for (int c = 0; c < 3; ++c) {
    BaseStatisticsChannel(Row(base, c, y - 1), Row(base, c, y), Row(base, c, y + 1), width, mean[c],
                          variance[c]);
  }
}

// Where each pixel x in [begin, end) of a row samples the lookup image, clamped to it (border
// padding).
__attribute__((noinline)) void SampleCoordinates(
    const WarpGeometry& geometry, int begin, int end, const int16_t* __restrict raw,
    const float* __restrict ray_x, const float* __restrict ray_y, const float* __restrict ray_z,
    float* __restrict sample_x, float* __restrict sample_y) {
  const float width_m1 = static_cast<float>(geometry.width - 1);
  const float height_m1 = static_cast<float>(geometry.height - 1);
  const float x_scale = width_m1 / 2.f, y_scale = height_m1 / 2.f;
  const float depth_numerator = geometry.depth_numerator;
  float p[12];
  for (int i = 0; i < 12; ++i) p[i] = geometry.projection[i];
  for (int x = begin; x < end; ++x) {
    const float d = static_cast<float>(raw[x]) / static_cast<float>(kDisparityScale);
    const float depth = depth_numerator / (d + 1e-7f) * static_cast<float>(raw[x] > 0);
    const float cam_x = ray_x[x] * depth, cam_y = ray_y[x] * depth, cam_z = ray_z[x] * depth;
    const float px = ((p[0] * cam_x + p[1] * cam_y) + p[2] * cam_z) + p[3] * 1.f;
    const float py = ((p[4] * cam_x + p[5] * cam_y) + p[6] * cam_z) + p[7] * 1.f;
    const float pz = ((p[8] * cam_x + p[9] * cam_y) + p[10] * cam_z) + p[11] * 1.f;
    const float u = px / (pz + kProjectionEps);
    const float v = py / (pz + kProjectionEps);
    const float grid_x = ((u / width_m1) - 0.5f) * 2.f;
    const float grid_y = ((v / height_m1) - 0.5f) * 2.f;
    const float sx = (grid_x + 1.f) * x_scale, sy = (grid_y + 1.f) * y_scale;
    const float sx_low = sx > 0.f ? sx : 0.f, sy_low = sy > 0.f ? sy : 0.f;
    sample_x[x] = sx_low < width_m1 ? sx_low : width_m1;
    sample_y[x] = sy_low < height_m1 ? sy_low : height_m1;
  }
}

// One channel's bilinear sample from the four weights; the east and south neighbours are read
// even where they fall on the border column or row (memory the planes have) and then replaced
// by 0, as grid_sample's zero weight outside the image does.
// east_inside and south_inside are 1 where that neighbour is in the image, else 0: a product, not a
// select, keeps the loads unconditional (gathers), and as every value is finite and >= 0 its bits
// are those of the select.
inline float BilinearSample(const float* __restrict origin, int at, int stride, float east_inside,
                            float south_inside, float w_nw, float w_ne, float w_sw, float w_se) {
  const float nw = origin[at], ne = origin[at + 1];
  const float sw = origin[at + stride], se = origin[at + stride + 1];
  const float v_ne = ne * east_inside, v_sw = sw * south_inside;
  const float v_se = (se * east_inside) * south_inside;
  return __builtin_fmaf(v_se, w_se,
                        __builtin_fmaf(v_sw, w_sw, __builtin_fmaf(v_ne, w_ne, nw * w_nw)));
}

// Bilinear samples at (sample_x, sample_y), which lie inside the image, for x in [begin, end).
// The lookup planes come as restrict pointers so that the compiler may gather from them.
__attribute__((noinline)) void Bilinear(const float* __restrict origin0,
                                        const float* __restrict origin1,
                                        const float* __restrict origin2, int stride, int width,
                                        int height, int begin, int end,
                                        const float* __restrict sample_x,
                                        const float* __restrict sample_y, float* __restrict out0,
                                        float* __restrict out1, float* __restrict out2) {
  for (int x = begin; x < end; ++x) {
    const float sx = sample_x[x], sy = sample_y[x];
    const int ix = static_cast<int>(sx), iy = static_cast<int>(sy);  // floor: both are >= 0
    const float east = sx - static_cast<float>(ix), west = 1.f - east;
    const float south = sy - static_cast<float>(iy), north = 1.f - south;
    const float w_nw = north * west, w_ne = north * east;
    const float w_sw = south * west, w_se = south * east;
    const float east_inside = ix + 1 < width ? 1.f : 0.f;
    const float south_inside = iy + 1 < height ? 1.f : 0.f;
    const int at = iy * stride + ix;
    const auto sample = [&](const float* origin) {
      return BilinearSample(origin, at, stride, east_inside, south_inside, w_nw, w_ne, w_sw, w_se);
    };
    out0[x] = sample(origin0);
    out1[x] = sample(origin1);
    out2[x] = sample(origin2);
  }
}

// Whether raw and previous differ anywhere in [begin, end).
__attribute__((noinline)) bool AnyDiffers(const int16_t* __restrict raw,
                                          const int16_t* __restrict previous, int begin, int end) {
  int differs = 0;
  for (int x = begin; x < end; ++x) differs |= raw[x] != previous[x];
  return differs != 0;
}

// The warp runs over spans of whole blocks of this many pixels: a block whose disparities all
// equal the previous candidate's keeps its warp, any other is warped whole (a pixel of the same
// disparity gets the same value again), so that the loops need no per-pixel branch.
constexpr int kWarpBlock = 16;

void WarpRow(const WarpGeometry& geometry, const Planes& lookup, const int16_t* raw,
             const int16_t* previous_raw, const float* ray_x, const float* ray_y,
             const float* ray_z, float* sample_x, float* sample_y, float* const out[3]) {
  const int width = geometry.width;
  const auto warp_span = [&](int begin, int end) {
    SampleCoordinates(geometry, begin, end, raw, ray_x, ray_y, ray_z, sample_x, sample_y);
    Bilinear(lookup.origin[0], lookup.origin[1], lookup.origin[2],
             static_cast<int>(lookup.stride),  // a hint image's planes: far below 2^31 floats
             width, geometry.height, begin, end, sample_x, sample_y, out[0], out[1], out[2]);
  };
  int span_begin = -1;  // where the span of blocks to warp begins; -1: no span open
  for (int begin = 0; begin < width; begin += kWarpBlock) {
    const int end = begin + kWarpBlock < width ? begin + kWarpBlock : width;
    const bool warp = previous_raw == nullptr || AnyDiffers(raw, previous_raw, begin, end);
    if (warp && span_begin < 0) span_begin = begin;
    if (!warp && span_begin >= 0) {
      warp_span(span_begin, begin);
      span_begin = -1;
    }
  }
  if (span_begin >= 0) warp_span(span_begin, width);
}

// One channel of a row: the SSIM term clamp((1 - SSIM)/2, 0, 1) and |y - x|, where x is the
// warped image (rows above, at and below y) and y the base image.
__attribute__((noinline)) void SsimAndL1Row(const float* __restrict xa, const float* __restrict xc,
                                            const float* __restrict xb, const float* __restrict ya,
                                            const float* __restrict yc, const float* __restrict yb,
                                            const float* __restrict mu_y,
                                            const float* __restrict sigma_y, int width,
                                            float* __restrict ssim_out, float* __restrict l1_out) {
  for (int x = 0; x < width; ++x) {
    const float mu_x = BoxMean(xa, xc, xb, x);
    const float sigma_x = BoxMeanOfProducts(xa, xc, xb, xa, xc, xb, x) - mu_x * mu_x;
    const float sigma_xy = BoxMeanOfProducts(xa, xc, xb, ya, yc, yb, x) - mu_x * mu_y[x];
    const float numerator = ((2.f * mu_x) * mu_y[x] + kSsimC1) * (2.f * sigma_xy + kSsimC2);
    const float denominator =
        ((mu_x * mu_x + mu_y[x] * mu_y[x]) + kSsimC1) * ((sigma_x + sigma_y[x]) + kSsimC2);
    const float ssim = (1.f - numerator / denominator) / 2.f;
    ssim_out[x] = ssim < 0.f ? 0.f : (ssim > 1.f ? 1.f : ssim);
    l1_out[x] = __builtin_fabsf(yc[x] - xc[x]);
  }
}

__attribute__((noinline)) void CombineChannels(
    const float* __restrict s0, const float* __restrict s1, const float* __restrict s2,
    const float* __restrict l0, const float* __restrict l1, const float* __restrict l2, int count,
    float* __restrict loss) {
  for (int i = 0; i < count; ++i) {
    const float ssim = ((s0[i] + s1[i]) + s2[i]) / 3.f;
    const float l1_mean = ((l0[i] + l1[i]) + l2[i]) / 3.f;
    loss[i] = 0.85f * ssim + 0.15f * l1_mean;
  }
}

void LossRow(const Planes& warped, const Planes& base, const float* const mean[3],
             const float* const variance[3], int y, int begin, int end, int width, float* scratch,
             float* loss) {
  const int count = end - begin;
  float* const ssim_term = scratch;
  float* const l1_term = scratch + 3 * static_cast<ptrdiff_t>(width);
  for (int c = 0; c < 3; ++c) {
    SsimAndL1Row(Row(warped, c, y - 1) + begin, Row(warped, c, y) + begin,
                 Row(warped, c, y + 1) + begin, Row(base, c, y - 1) + begin,
                 Row(base, c, y) + begin, Row(base, c, y + 1) + begin, mean[c] + begin,
                 variance[c] + begin, count, ssim_term + c * static_cast<ptrdiff_t>(width),
                 l1_term + c * static_cast<ptrdiff_t>(width));
  }
  CombineChannels(ssim_term, ssim_term + width, ssim_term + 2 * static_cast<ptrdiff_t>(width),
                  l1_term, l1_term + width, l1_term + 2 * static_cast<ptrdiff_t>(width), count,
                  loss + begin);
}

// Skipped pixels (fusion.cc's spans) repeat an earlier (disparity, loss) pair, which leaves
// the runner-up's minimum unchanged, so the skip stays exact here too.
__attribute__((noinline)) void TrackRunnerUp(const int16_t* __restrict raw,
                                             const float* __restrict loss,
                                             const float* __restrict best, int begin, int end,
                                             bool holes_compete, int16_t* __restrict winner,
                                             float* __restrict other) {
  for (int x = begin; x < end; ++x) {
    if (!holes_compete && raw[x] <= 0) continue;  // holes are no candidates under never-win
    const int16_t d = raw[x] > 0 ? raw[x] : 0;
    if (loss[x] < best[x]) {
      if (d != winner[x]) other[x] = best[x];  // +inf before the first winner
      winner[x] = d;
    } else if (d != winner[x] && loss[x] < other[x]) {
      other[x] = loss[x];
    }
  }
}

// The argmin step for one choice of whether holes compete and whether the lowest hole loss is
// tracked (hole[x] = the lower of hole[x] and loss[x] where raw <= 0). Every operand is loaded
// unconditionally, so that each case is one plain vector loop.
template <bool kHolesCompete, bool kTrackHole>
__attribute__((noinline)) void ArgminStepOf(const int16_t* __restrict raw,
                                            const float* __restrict loss, int begin, int end,
                                            uint8_t candidate, float* __restrict best,
                                            uint8_t* __restrict index, float* __restrict hole) {
  for (int x = begin; x < end; ++x) {
    const float value = loss[x], lowest = best[x];
    const bool is_hole = raw[x] <= 0;
    const bool wins = (kHolesCompete | !is_hole) & (value < lowest);
    best[x] = wins ? value : lowest;
    index[x] = wins ? candidate : index[x];
    if constexpr (kTrackHole) {
      const float lowest_hole = hole[x];
      hole[x] = is_hole & (value < lowest_hole) ? value : lowest_hole;
    }
  }
}

void ArgminStep(const int16_t* raw, const float* loss, int begin, int end, bool holes_compete,
                uint8_t candidate, float* best, uint8_t* index, float* hole) {
  if (hole != nullptr) {
    (holes_compete ? ArgminStepOf<true, true> : ArgminStepOf<false, true>)(raw, loss, begin, end,
                                                                           candidate, best, index,
                                                                           hole);
  } else {
    (holes_compete ? ArgminStepOf<true, false> : ArgminStepOf<false, false>)(raw, loss, begin, end,
                                                                             candidate, best, index,
                                                                             hole);
  }
}

void ScoreRow(const int16_t* raw, const float* loss, int begin, int end, bool holes_compete,
              uint8_t candidate, float* best, uint8_t* index, int16_t* winner, float* other,
              float* hole) {
  if (winner != nullptr) TrackRunnerUp(raw, loss, best, begin, end, holes_compete, winner, other);
  ArgminStep(raw, loss, begin, end, holes_compete, candidate, best, index, hole);
}

// One candidate's part of HintRow: where it won, its disparity and setting.
__attribute__((noinline)) void TakeWinner(const int16_t* __restrict row, uint8_t setting_value,
                                          uint8_t candidate, const uint8_t* __restrict index,
                                          int width, int16_t* __restrict disparity,
                                          uint8_t* __restrict setting) {
  for (int x = 0; x < width; ++x) {
    const bool won = index[x] == candidate;
    const int16_t value = row[x], kept = disparity[x];
    const uint8_t kept_setting = setting[x];
    disparity[x] = won ? value : kept;
    setting[x] = won ? setting_value : kept_setting;
  }
}

// Holes (raw <= 0) and pixels no candidate won (INT16_MIN) become "no hint": 0, or
// `zero_disparity_hole` where the winner's disparity was exactly 0; returns the pixels with a hint.
__attribute__((noinline)) int KeepHints(int width, uint8_t no_hint_setting,
                                        int16_t zero_disparity_hole,
                                        int16_t* __restrict disparity,
                                        uint8_t* __restrict setting) {
  int hints = 0;
  for (int x = 0; x < width; ++x) {
    const int16_t value = disparity[x];
    const uint8_t kept_setting = setting[x];
    const bool has_hint = value > 0;
    const int16_t hole = value == 0 ? zero_disparity_hole : static_cast<int16_t>(0);
    disparity[x] = has_hint ? value : hole;
    setting[x] = has_hint ? kept_setting : no_hint_setting;
    hints += has_hint ? 1 : 0;
  }
  return hints;
}

int HintRow(const int16_t* const* rows, const uint8_t* settings, int candidates,
            const uint8_t* index, int width, uint8_t no_hint_setting, int16_t zero_disparity_hole,
            int16_t* disparity, uint8_t* setting) {
  for (int x = 0; x < width; ++x) {
    disparity[x] = INT16_MIN;  // no winner
    setting[x] = no_hint_setting;
  }
  for (int k = 0; k < candidates; ++k) {
    TakeWinner(rows[k], settings[k], static_cast<uint8_t>(k), index, width, disparity, setting);
  }
  return KeepHints(width, no_hint_setting, zero_disparity_hole, disparity, setting);
}

__attribute__((noinline)) void AgreementRow(const int16_t* __restrict candidate,
                                            const int16_t* __restrict disparity, int width,
                                            uint8_t* __restrict agreement) {
  for (int x = 0; x < width; ++x) {
    const int16_t value = candidate[x], d = disparity[x];
    // In 16 bits, so that it runs 16 lanes at a time: both > 0, so value - d cannot wrap around
    // to [-16, 16], and |value - d| <= 16 is (value - d + 16) <= 32 as an unsigned.
    const auto shifted = static_cast<uint16_t>(value - d + kDisparityScale);
    agreement[x] += static_cast<uint8_t>((value > 0) & (d > 0) & (shifted <= 2 * kDisparityScale));
  }
}

}  // namespace

const Kernels kKernels = {&UnitRowOfPlanes, &BaseStatisticsRow, &WarpRow,     &LossRow,
                          &ScoreRow,        &HintRow,           &AgreementRow};

}  // namespace depth_hints::fusion_kernels::DEPTH_HINTS_FUSION_ISA
