// The native SGBM sweep's arithmetic, compiled once per instruction set: DEPTH_HINTS_SGBM_ISA
// names the namespace (baseline or avx2) and the build adds -mavx2 for the second copy.
//
// The same integer operations run on every path (16-lane int16 GCC vectors, which the compiler
// maps to two SSE2 or one AVX2 register), so the output bits cannot depend on the path; only the
// horizontal minimum of lanes that are never negative and the any-lane test of a mask use
// SSE4.1 / AVX instructions on the AVX2 path, which give the same values. This file must not
// instantiate a template or an inline function that other files also use: the linker could then
// pick its AVX2 copy for baseline code. It therefore uses only plain loops, its own internal
// helpers and compiler builtins (no standard-library templates).
//
// Per image row, for all settings at once:
//  1. the Birchfield-Tomasi cost of every pixel and disparity below the largest disparity count
//     (6 planes: 3 clipped horizontal Sobel responses and 3 intensities >> 2), once;
//  2. for each half window > 0 in use, the clamped box sum of those costs, once (the few
//     columns beside each setting's left border, where OpenCV's clamp differs, per setting);
//  3. per setting, SGM along 5 directions: right-to-left first (it only needs this row, and it
//     starts the per-pixel sum S), then one left-to-right sweep that adds the left, upper-left,
//     upper and upper-right paths and, at each pixel, picks the disparity, checks uniqueness,
//     refines it to 1/16 px and records the right view's best match for the left-right check.
#include "stereo/sgbm_kernels.h"

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace depth_hints::sgbm_kernels::DEPTH_HINTS_SGBM_ISA {
namespace {

typedef int16_t V __attribute__((vector_size(32)));
typedef int16_t V8 __attribute__((vector_size(16)));
constexpr int kLanes = 16;
constexpr int kMaxCost = 32767;
constexpr int kInvalid = -16;  // (minDisparity - 1) * 16
// Path vectors of D values lie kPad apart, the gap between two holding the pads (d = -1 of one,
// d = D of the other); a block of n vectors takes n * PathStride(D) + kPad elements.
constexpr int kPad = 16;

inline V Load(const int16_t* p) {
  V v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline void Store(int16_t* p, V v) { __builtin_memcpy(p, &v, sizeof v); }
typedef uint8_t Bytes32 __attribute__((vector_size(32)));
inline Bytes32 LoadBytes32(const uint8_t* p) {
  Bytes32 b;
  __builtin_memcpy(&b, p, sizeof b);
  return b;
}
inline Bytes32 SplatBytes(int x) { return Bytes32{} + static_cast<uint8_t>(x); }
inline Bytes32 MaxBytes(Bytes32 a, Bytes32 b) { return a > b ? a : b; }
inline Bytes32 MinBytes(Bytes32 a, Bytes32 b) { return a < b ? a : b; }
// max(a - b, 0) of bytes (psubusb).
inline Bytes32 SaturatingSub(Bytes32 a, Bytes32 b) { return a - MinBytes(a, b); }
// Bytes 0-15 and 16-31 as int16 lanes.
inline V WidenLow(Bytes32 b) {
  return __builtin_convertvector(
      __builtin_shufflevector(b, b, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15), V);
}
inline V WidenHigh(Bytes32 b) {
  return __builtin_convertvector(
      __builtin_shufflevector(b, b, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31),
      V);
}
inline V Splat(int x) {
  const int16_t s = static_cast<int16_t>(x);
  return V{s, s, s, s, s, s, s, s, s, s, s, s, s, s, s, s};
}
inline V Min(V a, V b) { return a < b ? a : b; }  // pminsw / vpminsw on every path
// Lane masks (-1 / 0). Without AVX2, GCC would compare a 32-byte vector lane by lane in scalar
// code, so the baseline compares two 16-byte halves (the same result).
#if defined(__AVX2__)
inline V Less(V a, V b) { return a < b; }
inline V Equal(V a, V b) { return a == b; }
#else
template <typename Compare>
inline V ByHalves(V a, V b, Compare compare) {
  V8 a0, a1, b0, b1;
  __builtin_memcpy(&a0, &a, sizeof a0);
  __builtin_memcpy(&a1, reinterpret_cast<const char*>(&a) + sizeof a0, sizeof a1);
  __builtin_memcpy(&b0, &b, sizeof b0);
  __builtin_memcpy(&b1, reinterpret_cast<const char*>(&b) + sizeof b0, sizeof b1);
  const V8 r0 = compare(a0, b0), r1 = compare(a1, b1);
  V r;
  __builtin_memcpy(&r, &r0, sizeof r0);
  __builtin_memcpy(reinterpret_cast<char*>(&r) + sizeof r0, &r1, sizeof r1);
  return r;
}
inline V Less(V a, V b) {
  return ByHalves(a, b, [](V8 x, V8 y) { return V8(x < y); });
}
inline V Equal(V a, V b) {
  return ByHalves(a, b, [](V8 x, V8 y) { return V8(x == y); });
}
#endif
inline V Select(V mask, V a, V b) { return (a & mask) | (b & ~mask); }
// The least lane. Reduced in 8-lane halves: shuffles of 16-byte vectors are single SSE2
// instructions.
inline int HMin(V v) {
  V8 m, high;
  __builtin_memcpy(&m, &v, sizeof m);
  __builtin_memcpy(&high, reinterpret_cast<const char*>(&v) + sizeof m, sizeof high);
  m = m < high ? m : high;
  V8 s = __builtin_shufflevector(m, m, 4, 5, 6, 7, 0, 1, 2, 3);
  m = m < s ? m : s;
  s = __builtin_shufflevector(m, m, 2, 3, 0, 1, 6, 7, 4, 5);
  m = m < s ? m : s;
  s = __builtin_shufflevector(m, m, 1, 0, 3, 2, 5, 4, 7, 6);
  m = m < s ? m : s;
  return m[0];
}
#if defined(__AVX2__)
// HMin of a vector whose lanes are all >= 0, where they order as unsigned values too: SSE4.1's
// unsigned minimum of the halves and its horizontal minimum of 8 lanes (phminposuw).
inline int HMinNonNegative(V v) {
  __m256i whole;
  __builtin_memcpy(&whole, &v, sizeof whole);
  const __m128i halves =
      _mm_min_epu16(_mm256_castsi256_si128(whole), _mm256_extracti128_si256(whole, 1));
  return _mm_extract_epi16(_mm_minpos_epu16(halves), 0);
}
// Whether any lane of a mask (-1 / 0 lanes) is set.
inline bool AnyLane(V mask) {
  __m256i whole;
  __builtin_memcpy(&whole, &mask, sizeof whole);
  return !_mm256_testz_si256(whole, whole);
}
#else
inline int HMinNonNegative(V v) { return HMin(v); }
inline bool AnyLane(V mask) { return HMin(mask) < 0; }
#endif
inline int MinInt(int a, int b) { return a < b ? a : b; }
inline int MaxInt(int a, int b) { return a > b ? a : b; }
inline size_t RoundUp(size_t n) { return (n + kLanes - 1) / kLanes * kLanes; }

// Where every buffer lives in the workspace (offsets in int16 elements, 32-byte aligned).
struct Layout {
  int width = 0, height = 0, max_d = 0, min_d = 0, max_hw = 0, ring_rows = 0;
  size_t plane_stride = 0;  // bytes per prefiltered plane
  size_t left_planes = 0, right_planes = 0, left_low = 0, left_high = 0, right_low = 0,
         right_high = 0;
  size_t cost_ring = 0, disp2 = 0, disp2_cost = 0, zero_path = 0, needed = 0, total = 0;
  // Per setting (index < num_settings; at most 64 settings).
  static constexpr int kMaxSettings = 64;
  size_t vertical[kMaxSettings] = {}, box[kMaxSettings] = {};  // of the first setting with its hw
  size_t paths[kMaxSettings] = {}, path_mins[kMaxSettings] = {}, sums[kMaxSettings] = {};
  size_t edge[kMaxSettings] = {}, left_path[kMaxSettings] = {};
  size_t pixel_sum[kMaxSettings] = {};
  int box_owner[kMaxSettings] = {};
};

size_t PathStride(int d) { return static_cast<size_t>(d) + kPad; }
size_t PathBlock(size_t vectors, int d) { return vectors * PathStride(d) + kPad; }
int Width1(const KernelInput& in, int s) { return in.width - in.settings[s].num_disparities; }

Layout MakeLayout(const KernelInput& in) {
  Layout l;
  l.width = in.width;
  l.height = in.height;
  l.min_d = in.width;
  for (int s = 0; s < in.num_settings; ++s) {
    const KernelSetting& st = in.settings[s];
    if (Width1(in, s) <= 0) continue;
    l.max_d = MaxInt(l.max_d, st.num_disparities);
    l.min_d = MinInt(l.min_d, st.num_disparities);
    l.max_hw = MaxInt(l.max_hw, st.half_window);
  }
  l.ring_rows = 2 * l.max_hw + 1;
  size_t at = 0;
  auto take = [&at](size_t elements) {
    const size_t start = at;
    at += RoundUp(elements);
    return start;
  };
  const size_t w = static_cast<size_t>(in.width);
  l.plane_stride = RoundUp(w + 2 * kLanes);
  const size_t plane_elements = (6 * l.plane_stride + 1) / 2;
  l.left_planes = take(plane_elements);
  l.right_planes = take(plane_elements);
  l.left_low = take(plane_elements);
  l.left_high = take(plane_elements);
  l.right_low = take(plane_elements);
  l.right_high = take(plane_elements);
  const size_t cost_row = w * static_cast<size_t>(l.max_d);
  l.cost_ring = take(cost_row * static_cast<size_t>(l.ring_rows));
  l.disp2 = take(w);
  l.disp2_cost = take(w);
  l.needed = take(w);
  l.zero_path = take(PathBlock(1, l.max_d));
  for (int s = 0; s < in.num_settings; ++s) {
    const KernelSetting& st = in.settings[s];
    const int w1 = Width1(in, s);
    if (w1 <= 0) continue;
    const size_t d = static_cast<size_t>(st.num_disparities);
    l.box_owner[s] = s;
    for (int o = 0; o < s; ++o) {
      if (Width1(in, o) > 0 && in.settings[o].half_window == st.half_window) {
        l.box_owner[s] = o;
        break;
      }
    }
    if (st.half_window > 0 && l.box_owner[s] == s) {
      l.vertical[s] = take(cost_row);
      l.box[s] = take(cost_row);
    }
    const size_t slots = static_cast<size_t>(w1) + 2;
    l.paths[s] = take(PathBlock(2 * slots * 3, st.num_disparities));
    l.path_mins[s] = take(2 * slots * 3);
    // The right-to-left path of every pixel of the row, padded as a path block: the pass reads
    // each pixel's neighbour's from it, the left-to-right pass its sum.
    l.sums[s] = take(PathBlock(static_cast<size_t>(w1), st.num_disparities));
    l.edge[s] = take(static_cast<size_t>(st.half_window) * d);
    l.left_path[s] = take(PathBlock(2, st.num_disparities));
    l.pixel_sum[s] = take(d);
  }
  l.total = at + kLanes;  // room to align the base pointer
  return l;
}

// The largest disparity count of a matched setting that is <= x (the disparities column x needs).
int NeededDisparities(const KernelInput& in, int x) {
  int need = 0;
  for (int s = 0; s < in.num_settings; ++s) {
    const int d = in.settings[s].num_disparities;
    if (d < in.width && d <= x) need = MaxInt(need, d);
  }
  return need;
}

// Row y of an RGB image as OpenCV's SGBM sees it: planes 0-2 the clipped horizontal Sobel
// response of each channel (+ftzero), planes 3-5 the intensities; both border columns ftzero.
// `flip` stores column x at width-1-x.
void Prefilter(const uint8_t* image, size_t step, int width, int height, int y, int ftzero,
               uint8_t* planes, size_t stride, bool flip) {
  const uint8_t* row = image + static_cast<size_t>(y) * step;
  const uint8_t* above = y > 0 ? row - step : row;
  const uint8_t* below = y < height - 1 ? row + step : row;
  for (int c = 0; c < 6; ++c) {
    planes[c * stride] = static_cast<uint8_t>(ftzero);
    planes[c * stride + width - 1] = static_cast<uint8_t>(ftzero);
  }
  for (int x = 1; x < width - 1; ++x) {
    const size_t at = static_cast<size_t>(flip ? width - 1 - x : x);
    for (int c = 0; c < 3; ++c) {
      const int i = 3 * x + c;
      const int sobel =
          (row[i + 3] - row[i - 3]) * 2 + above[i + 3] - above[i - 3] + below[i + 3] - below[i - 3];
      planes[c * stride + at] =
          static_cast<uint8_t>(MinInt(MaxInt(sobel, -ftzero), ftzero) + ftzero);
      planes[(c + 3) * stride + at] = row[i];
    }
  }
}

// Per plane value, the min and max over it and its half-way points to both neighbours (at the
// borders, itself).
inline void HalfNeighbourRange(const uint8_t* plane, int x, int width, uint8_t* low,
                               uint8_t* high) {
  const int v = plane[x];
  const int left = x > 0 ? (v + plane[x - 1]) / 2 : v;
  const int right = x < width - 1 ? (v + plane[x + 1]) / 2 : v;
  *low = static_cast<uint8_t>(MinInt(MinInt(left, right), v));
  *high = static_cast<uint8_t>(MaxInt(MaxInt(left, right), v));
}

// HalfNeighbourRange of every value of a plane row; the interior without branches, so that it
// vectorises.
void NeighbourRanges(const uint8_t* __restrict plane, int width, uint8_t* __restrict low,
                     uint8_t* __restrict high) {
  for (int x = 1; x < width - 1; ++x) {
    const int v = plane[x];
    const int left = (v + plane[x - 1]) >> 1, right = (v + plane[x + 1]) >> 1;
    low[x] = static_cast<uint8_t>(MinInt(MinInt(left, right), v));
    high[x] = static_cast<uint8_t>(MaxInt(MaxInt(left, right), v));
  }
  HalfNeighbourRange(plane, 0, width, &low[0], &high[0]);
  HalfNeighbourRange(plane, width - 1, width, &low[width - 1], &high[width - 1]);
}

// Where PixelCostRow keeps the prefiltered planes of one row of each image (6 planes each,
// Layout::plane_stride apart) and their half-neighbour ranges.
struct RowPlanes {
  uint8_t* left;
  uint8_t* right;
  uint8_t* left_low;
  uint8_t* left_high;
  uint8_t* right_low;
  uint8_t* right_high;
};

// The pixel cost of row y for columns x >= min_d and disparities below needed[x]
// (NeededDisparities).
void PixelCostRow(const KernelInput& in, const Layout& l, const int16_t* needed,
                  const RowPlanes& planes, int y, int16_t* cost) {
  const int w = in.width;
  const size_t stride = l.plane_stride;
  Prefilter(in.left, in.left_step, w, in.height, y, in.params.ftzero, planes.left, stride, false);
  Prefilter(in.right, in.right_step, w, in.height, y, in.params.ftzero, planes.right, stride, true);
  for (int c = 0; c < 6; ++c) {
    const size_t at = c * stride;
    NeighbourRanges(planes.left + at, w, planes.left_low + at, planes.left_high + at);
    NeighbourRanges(planes.right + at, w, planes.right_low + at, planes.right_high + at);
  }
  const V zero = Splat(0);
  for (int x = l.min_d; x < w; ++x) {
    const int need = needed[x];
    int u[6], u_low[6], u_high[6];
    for (int c = 0; c < 6; ++c) {
      u[c] = planes.left[c * stride + x];
      u_low[c] = planes.left_low[c * stride + x];
      u_high[c] = planes.left_high[c * stride + x];
    }
    // Right column x - d sits at flipped index w - 1 - x + d.
    const size_t base = static_cast<size_t>(w - 1 - x);
    int16_t* out = cost + static_cast<size_t>(x) * l.max_d;
    // 32 disparities at a time in bytes (every difference below is 0..255; the planes have room
    // to read 16 past the last), kept as the first 16 where fewer are needed.
    for (int d = 0; d < need; d += 2 * kLanes) {
      Bytes32 intensity = {};  // the sum of the intensity planes' costs >> 2, at most 3 * 63
      V sobel[2] = {zero, zero};
      for (int c = 0; c < 6; ++c) {
        const size_t at = c * stride + base + d;
        const Bytes32 v = LoadBytes32(planes.right + at);
        const Bytes32 v_low = LoadBytes32(planes.right_low + at);
        const Bytes32 v_high = LoadBytes32(planes.right_high + at);
        const Bytes32 uu = SplatBytes(u[c]);
        const Bytes32 c0 = MaxBytes(SaturatingSub(uu, v_high), SaturatingSub(v_low, uu));
        const Bytes32 c1 = MaxBytes(SaturatingSub(v, SplatBytes(u_high[c])),
                                    SaturatingSub(SplatBytes(u_low[c]), v));
        const Bytes32 diff = MinBytes(c0, c1);
        if (c < 3) {
          sobel[0] += WidenLow(diff);
          sobel[1] += WidenHigh(diff);
        } else {
          intensity += diff >> 2;
        }
      }
      Store(out + d, sobel[0] + WidenLow(intensity));
      if (d + kLanes < need) Store(out + d + kLanes, sobel[1] + WidenHigh(intensity));
    }
  }
}

// One row of SGM for one setting: C(i) is the aggregated cost of column D + i.
struct SgmRowInputs {
  const int16_t* box;   // row of the shared aggregated cost (column x at x * max_d)
  const int16_t* edge;  // half_window columns beside the left border, D each
  int half_window;
};

void SgmRow(const KernelInput& in, const Layout& l, int16_t* ws, int s, int y,
            const SgmRowInputs& c_in, int16_t* disp_row) {
  const KernelSetting& st = in.settings[s];
  const int w = in.width, nd = st.num_disparities, w1 = w - nd;
  const size_t stride = PathStride(nd);
  const int p1 = in.params.p1, p2 = in.params.p2;
  const V p1v = Splat(p1);
  auto cost_of = [&](int i) -> const int16_t* {
    return i < c_in.half_window ? c_in.edge + static_cast<size_t>(i) * nd
                                : c_in.box + static_cast<size_t>(nd + i) * l.max_d;
  };
  int16_t* paths = ws + l.paths[s];
  int16_t* path_mins = ws + l.path_mins[s];
  const size_t row_elements = (static_cast<size_t>(w1) + 2) * 3 * stride;
  const size_t row_mins = (static_cast<size_t>(w1) + 2) * 3;
  // Paths of the previous row (slot i + 1 holds column i; slots 0 and w1 + 1 are zero).
  const int16_t* prev = paths + (y & 1) * row_elements + kPad;
  int16_t* cur = paths + ((y + 1) & 1) * row_elements + kPad;
  const int16_t* prev_min = path_mins + (y & 1) * row_mins;
  int16_t* cur_min = path_mins + ((y + 1) & 1) * row_mins;
  const int16_t* zero_path = ws + l.zero_path + kPad;
  int16_t* sums = ws + l.sums[s] + kPad;
  int16_t* pixel_sum = ws + l.pixel_sum[s];
  int16_t* disp2 = ws + l.disp2;
  int16_t* disp2_cost = ws + l.disp2_cost;
  const int nv = nd / kLanes;

  // Right to left: S = L4.
  {
    const int16_t* p = zero_path;
    int m = 0;
    for (int i = w1 - 1; i >= 0; --i) {
      int16_t* out = sums + static_cast<size_t>(i) * stride;
      const int16_t* c = cost_of(i);
      const V mv = Splat(m), limit = Splat(m + p2);
      V low = Splat(kMaxCost);
      for (int j = 0; j < nv; ++j) {
        const int d = j * kLanes;
        const V best = Min(Min(Load(p + d), Min(Load(p + d - 1), Load(p + d + 1)) + p1v), limit);
        const V lr = Load(c + d) + (best - mv);
        Store(out + d, lr);
        low = Min(low, lr);
      }
      m = HMinNonNegative(low);
      p = out;
    }
  }

  for (int x = 0; x < w; ++x) {
    disp_row[x] = kInvalid;
    disp2[x] = kInvalid;
    disp2_cost[x] = kMaxCost;
  }
  V iota;
  for (int k = 0; k < kLanes; ++k) iota[k] = static_cast<int16_t>(k);
  const int ratio_base = 100 - in.params.uniqueness_ratio;

  // Left to right: the other four paths, then the choice at each pixel.
  const int16_t* p0 = zero_path;
  int m0 = 0;
  for (int i = 0; i < w1; ++i) {
    const size_t slot = static_cast<size_t>(i) + 1;
    const int16_t* p1p = prev + ((slot - 1) * 3 + 0) * stride;
    const int16_t* p2p = prev + (slot * 3 + 1) * stride;
    const int16_t* p3p = prev + ((slot + 1) * 3 + 2) * stride;
    const int m1 = prev_min[(slot - 1) * 3 + 0];
    const int m2 = prev_min[slot * 3 + 1];
    const int m3 = prev_min[(slot + 1) * 3 + 2];
    int16_t* o0 = ws + l.left_path[s] + (i & 1) * stride + kPad;
    int16_t* o1 = cur + (slot * 3 + 0) * stride;
    int16_t* o2 = cur + (slot * 3 + 1) * stride;
    int16_t* o3 = cur + (slot * 3 + 2) * stride;
    const int16_t* c = cost_of(i);
    const int16_t* srow = sums + static_cast<size_t>(i) * stride;
    const V m0v = Splat(m0), m1v = Splat(m1), m2v = Splat(m2), m3v = Splat(m3);
    const V lim0 = Splat(m0 + p2), lim1 = Splat(m1 + p2), lim2 = Splat(m2 + p2),
            lim3 = Splat(m3 + p2);
    V low0 = Splat(kMaxCost), low1 = low0, low2 = low0, low3 = low0, low_sum = low0;
    V first = Splat(0);  // per lane, the first disparity of its least sum
    V runner_up = low0;  // per lane, the least sum of its other disparities
    V lane_disparity = iota;
    for (int j = 0; j < nv; ++j, lane_disparity += Splat(kLanes)) {
      const int d = j * kLanes;
      const V cv = Load(c + d);
      const V l0 =
          cv + (Min(Min(Load(p0 + d), Min(Load(p0 + d - 1), Load(p0 + d + 1)) + p1v), lim0) - m0v);
      const V l1 =
          cv +
          (Min(Min(Load(p1p + d), Min(Load(p1p + d - 1), Load(p1p + d + 1)) + p1v), lim1) - m1v);
      const V l2 =
          cv +
          (Min(Min(Load(p2p + d), Min(Load(p2p + d - 1), Load(p2p + d + 1)) + p1v), lim2) - m2v);
      const V l3 =
          cv +
          (Min(Min(Load(p3p + d), Min(Load(p3p + d - 1), Load(p3p + d + 1)) + p1v), lim3) - m3v);
      Store(o0 + d, l0);
      Store(o1 + d, l1);
      Store(o2 + d, l2);
      Store(o3 + d, l3);
      low0 = Min(low0, l0);
      low1 = Min(low1, l1);
      low2 = Min(low2, l2);
      low3 = Min(low3, l3);
      const V total = Load(srow + d) + l0 + l1 + l2 + l3;
      Store(pixel_sum + d, total);
      const V lower = Less(total, low_sum);
      runner_up = Select(lower, low_sum, Min(runner_up, total));
      first = Select(lower, lane_disparity, first);
      low_sum = Min(low_sum, total);
    }
    // Path values and their sums are >= 0 (a cost plus a path's excess over its minimum).
    m0 = HMinNonNegative(low0);
    cur_min[slot * 3 + 0] = static_cast<int16_t>(HMinNonNegative(low1));
    cur_min[slot * 3 + 1] = static_cast<int16_t>(HMinNonNegative(low2));
    cur_min[slot * 3 + 2] = static_cast<int16_t>(HMinNonNegative(low3));
    p0 = o0;

    // The first disparity of least cost.
    const int min_sum = HMinNonNegative(low_sum);
    const int best =
        HMinNonNegative(Select(Equal(low_sum, Splat(min_sum)), first, Splat(kMaxCost)));
    // Unique when no disparity further than 1 from it has S * (100 - ratio) < min * 100,
    // i.e. S <= floor((min * 100 - 1) / (100 - ratio)).
    const int scaled = min_sum * 100 - 1;
    // (S stays below 32767, so capping the threshold there changes nothing.)
    const int threshold = scaled < 0 ? -1 : MinInt(scaled / ratio_base, kMaxCost - 1);
    // Of best - 1, best and best + 1 a lane holds at most one; its least sum away from them is
    // its runner-up where that one is its first least disparity, else its least sum.
    const V near_best =
        Equal(first, Splat(best - 1)) | Equal(first, Splat(best)) | Equal(first, Splat(best + 1));
    if (AnyLane(Less(Select(near_best, runner_up, low_sum), Splat(threshold + 1)))) continue;

    const int x = nd + i;
    const int x2 = x - best;
    if (disp2_cost[x2] >= min_sum) {  // left to right: on a tie the rightmost pixel wins
      disp2_cost[x2] = static_cast<int16_t>(min_sum);
      disp2[x2] = static_cast<int16_t>(best);
    }
    int d16 = best * 16;
    if (0 < best && best < nd - 1) {
      const int before = pixel_sum[best - 1], here = pixel_sum[best], after = pixel_sum[best + 1];
      const int denom2 = MaxInt(before + after - 2 * here, 1);
      d16 += ((before - after) * 16 + denom2) / (denom2 * 2);
    }
    disp_row[x] = static_cast<int16_t>(d16);
  }

  // Left-right check: invalid when neither rounding of the disparity meets a right-view match
  // within disp12_max_diff.
  const int max_diff = in.params.disp12_max_diff;
  for (int x = nd; x < w; ++x) {
    const int d1 = disp_row[x];
    if (d1 == kInvalid) continue;
    const int d_floor = d1 >> 4, d_ceil = (d1 + 15) >> 4;
    const int x_floor = x - d_floor, x_ceil = x - d_ceil;
    auto differs = [&](int xr, int d) {
      return 0 <= xr && xr < w && disp2[xr] >= 0 &&
             (disp2[xr] - d > max_diff || d - disp2[xr] > max_diff);
    };
    if (differs(x_floor, d_floor) && differs(x_ceil, d_ceil)) disp_row[x] = kInvalid;
  }
}

}  // namespace

size_t WorkspaceElements(const KernelInput& input) { return MakeLayout(input).total; }

void MatchSettings(const KernelInput& in, int16_t* workspace) {
  const Layout l = MakeLayout(in);
  int16_t* ws = reinterpret_cast<int16_t*>((reinterpret_cast<uintptr_t>(workspace) + 31) &
                                           ~static_cast<uintptr_t>(31));
  const int w = in.width, h = in.height;
  const int pad = kMaxCost - in.params.p1;  // a path value that never wins (see native_sgbm.cc)

  // Paths start at zero; every pad holds `pad`.
  auto init_paths = [&](int16_t* block, size_t vectors, int nd) {
    for (size_t k = 0; k < PathBlock(vectors, nd); ++k) block[k] = static_cast<int16_t>(pad);
    for (size_t v = 0; v < vectors; ++v) {
      int16_t* data = block + kPad + v * PathStride(nd);
      for (int d = 0; d < nd; ++d) data[d] = 0;
    }
  };
  if (l.max_d > 0) init_paths(ws + l.zero_path, 1, l.max_d);
  int16_t* needed = ws + l.needed;
  for (int x = 0; x < w; ++x) needed[x] = static_cast<int16_t>(NeededDisparities(in, x));
  for (int s = 0; s < in.num_settings; ++s) {
    const int w1 = Width1(in, s);
    if (w1 <= 0) continue;
    const int nd = in.settings[s].num_disparities;
    const size_t slots = static_cast<size_t>(w1) + 2;
    init_paths(ws + l.paths[s], 2 * slots * 3, nd);
    for (size_t k = 0; k < 2 * slots * 3; ++k) ws[l.path_mins[s] + k] = 0;
    init_paths(ws + l.left_path[s], 2, nd);
    init_paths(ws + l.sums[s], static_cast<size_t>(w1), nd);
  }

  const auto bytes_at = [ws](size_t offset) { return reinterpret_cast<uint8_t*>(ws + offset); };
  const RowPlanes planes = {bytes_at(l.left_planes), bytes_at(l.right_planes),
                            bytes_at(l.left_low),    bytes_at(l.left_high),
                            bytes_at(l.right_low),   bytes_at(l.right_high)};
  const size_t cost_row = static_cast<size_t>(w) * l.max_d;
  auto ring_row = [&](int row) { return ws + l.cost_ring + (row % l.ring_rows) * cost_row; };
  auto clamp_row = [&](int row) { return MinInt(MaxInt(row, 0), h - 1); };

  int next_cost_row = 0;
  for (int y = 0; y < h; ++y) {
    if (l.max_d > 0) {
      for (; next_cost_row <= MinInt(h - 1, y + l.max_hw); ++next_cost_row) {
        PixelCostRow(in, l, needed, planes, next_cost_row, ring_row(next_cost_row));
      }
    }
    // Box sums, once per half window.
    for (int s = 0; s < in.num_settings; ++s) {
      const int hw = in.settings[s].half_window;
      if (Width1(in, s) <= 0 || hw == 0 || l.box_owner[s] != s) continue;
      int16_t* vertical = ws + l.vertical[s];
      int16_t* box = ws + l.box[s];
      const int taps = 2 * hw + 1;
      const int16_t* window[2 * kMaxHalfWindow + 1];  // the rows, then the columns, summed
      for (int k = 0; k < taps; ++k) window[k] = ring_row(clamp_row(y + k - hw));
      for (int x = l.min_d; x < w; ++x) {
        const int need = needed[x];
        const size_t at = static_cast<size_t>(x) * l.max_d;
        for (int d = 0; d < need; d += kLanes) {
          V sum = Splat(0);
          for (int k = 0; k < taps; ++k) sum += Load(window[k] + at + d);
          Store(vertical + at + d, sum);
        }
      }
      for (int x = l.min_d + hw; x < w; ++x) {
        const int need = needed[x - hw];
        for (int k = 0; k < taps; ++k) {
          window[k] = vertical + static_cast<size_t>(MinInt(x + k - hw, w - 1)) * l.max_d;
        }
        int16_t* out = box + static_cast<size_t>(x) * l.max_d;
        for (int d = 0; d < need; d += kLanes) {
          V sum = Splat(0);
          for (int k = 0; k < taps; ++k) sum += Load(window[k] + d);
          Store(out + d, sum);
        }
      }
    }
    for (int s = 0; s < in.num_settings; ++s) {
      const KernelSetting& st = in.settings[s];
      int16_t* disp_row = st.raw + static_cast<size_t>(y) * w;
      if (Width1(in, s) <= 0) {
        for (int x = 0; x < w; ++x) disp_row[x] = kInvalid;
        continue;
      }
      const int hw = st.half_window, nd = st.num_disparities;
      SgmRowInputs c_in;
      c_in.half_window = hw;
      c_in.edge = ws + l.edge[s];
      if (hw == 0) {
        c_in.box = ring_row(y);
      } else {
        c_in.box = ws + l.box[l.box_owner[s]];
        const int16_t* vertical = ws + l.vertical[l.box_owner[s]];
        int16_t* edge = ws + l.edge[s];
        for (int i = 0; i < hw; ++i) {
          for (int d = 0; d < nd; d += kLanes) {
            V sum = Splat(0);
            for (int k = -hw; k <= hw; ++k) {
              const int x = MinInt(MaxInt(nd + i + k, nd), w - 1);
              sum += Load(vertical + static_cast<size_t>(x) * l.max_d + d);
            }
            Store(edge + static_cast<size_t>(i) * nd + d, sum);
          }
        }
      }
      SgmRow(in, l, ws, s, y, c_in, disp_row);
    }
  }
}

}  // namespace depth_hints::sgbm_kernels::DEPTH_HINTS_SGBM_ISA
