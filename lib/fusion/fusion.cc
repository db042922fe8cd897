#include "fusion/fusion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "fusion/fusion_kernels.h"

// The per-row arithmetic is in fusion_kernels.cc (one copy per instruction set); what is left
// here follows the same float32 recipe (-ffp-contract=off).

namespace depth_hints {

namespace fusion_kernels {

const Kernels& KernelsFor(KernelIsa isa) {
  return KernelCopy(isa, baseline::kKernels, DEPTH_HINTS_AVX2_COPY(avx2::kKernels));
}

}  // namespace fusion_kernels

namespace {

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
void ToUnitPlanes(const fusion_kernels::Kernels& kernels, const cv::Mat& rgb,
                  PaddedPlanes* planes) {
  planes->Resize(rgb.cols, rgb.rows);
  for (int y = 0; y < rgb.rows; ++y) {
    float* const out[3] = {planes->Row(0, y), planes->Row(1, y), planes->Row(2, y)};
    kernels.unit_row(rgb.ptr<uint8_t>(y), rgb.cols, out);
  }
  planes->ReflectBorder();
}

// Per-pixel statistics of the base image that every candidate's SSIM reuses.
struct BaseStatistics {
  std::array<cv::Mat, 3> mean;      // mu_y
  std::array<cv::Mat, 3> variance;  // sigma_y = box(y*y) - mu_y^2
};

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

// The camera ray [x, y, 1] -> invK [x, y, 1] of every pixel (BackprojectDepth before depth).
struct PixelRays {
  cv::Mat x, y, z;                            // CV_32F each
  std::array<float, 9> inverse_intrinsics{};  // what they were computed for
};

// Recomputes only when the size or the intrinsics changed.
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

// The warp's geometry: P = (K T)[:3] (row-major 3x4) for the stereo transform T = translation
// (t, 0, 0), and the depth of a disparity, fx * baseline / d.
fusion_kernels::WarpGeometry WarpGeometryOf(const HintCamera& camera, Side side) {
  const float t = (side == Side::kLeft ? -1.f : 1.f) * camera.baseline;
  return {camera.width,
          camera.height,
          camera.fx * camera.baseline,
          {camera.fx, 0.f, camera.cx, camera.fx * t,  //
           0.f, camera.fy, camera.cy, 0.f,            //
           0.f, 0.f, 1.f, 0.f}};
}

// Warps the lookup image into the base view with one candidate's disparity: the reference's
// backproject -> project -> normalise -> grid_sample(bilinear, border, align_corners=True).
// `sample_x` and `sample_y` are scratch rows of width floats. With `previous_disparity`,
// `warped` must hold the warp of that disparity: only blocks where the disparity differs are
// warped again (the warp depends only on the pixel and its disparity).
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

// loss[x] for x in [begin, end) of row y (fusion_kernels::Kernels::loss_row); `scratch` holds
// 6 * width floats.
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

using Span = std::pair<int, int>;  // [begin, end) of a row

// differs[x] |= a[x] != b[x]; out of line so that it vectorises (uint8_t may alias anything).
__attribute__((noinline)) void MarkDifferences(const int16_t* __restrict a,
                                               const int16_t* __restrict b, int width,
                                               uint8_t* __restrict differs) {
  for (int x = 0; x < width; ++x) differs[x] |= static_cast<uint8_t>(a[x] != b[x]);
}

// The spans of row y where a candidate's loss can differ from the previous candidate's: blocks
// of pixels whose 3x3 windows (reflect-101) hold a different disparity somewhere. Elsewhere the
// two losses are equal (the warp depends only on the pixel and its disparity), so the later
// candidate cannot win there and its loss need not be computed.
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

// The winner's disparity before any candidate was scored.
constexpr int16_t kNoWinner = std::numeric_limits<int16_t>::min();

}  // namespace

const char* HoleRuleName(HoleRule rule) {
  switch (rule) {
    case HoleRule::kReference:
      return "reference";
    case HoleRule::kNeverWin:
      return "never-win";
    case HoleRule::kConfidence:
      return "confidence";
    case HoleRule::kCrossCheck:
      return "cross-check";
  }
  return "";
}

std::optional<HoleRule> ParseHoleRule(const std::string& name) {
  for (HoleRule rule :
       {HoleRule::kReference, HoleRule::kNeverWin, HoleRule::kConfidence, HoleRule::kCrossCheck}) {
    if (name == HoleRuleName(rule)) return rule;
  }
  return std::nullopt;
}

const char* ConfidenceSignalName(ConfidenceSignal signal) {
  switch (signal) {
    case ConfidenceSignal::kLoss:
      return "loss";
    case ConfidenceSignal::kMargin:
      return "margin";
    case ConfidenceSignal::kIdentityMargin:
      return "identity-margin";
    case ConfidenceSignal::kHoleMargin:
      return "hole-margin";
    case ConfidenceSignal::kAgreement:
      return "agreement";
    case ConfidenceSignal::kCombined:
      return "combined";
    case ConfidenceSignal::kCombinedHole:
      return "combined-hole";
  }
  return "";
}

std::optional<ConfidenceSignal> ParseConfidenceSignal(const std::string& name) {
  for (size_t k = 0; k < kConfidenceSignalCount; ++k) {
    const auto signal = static_cast<ConfidenceSignal>(k);
    if (name == ConfidenceSignalName(signal)) return signal;
  }
  return std::nullopt;
}

namespace {

// value in [0, 1] -> 1 + round(254 value), 1..255 (clamped; rounding half up as std::lround
// does for non-negative values, without its library call: the fraction is exact in double).
inline uint8_t Quantise(double value) {
  const double scaled = 254 * (value > 0.0 ? (value < 1.0 ? value : 1.0) : 0.0);
  const int whole = static_cast<int>(scaled);
  return static_cast<uint8_t>(1 + whole + (scaled - whole >= 0.5 ? 1 : 0));
}

// The monotone maps of each signal to [0, 1] (higher = more likely right); their scales put
// the signals' typical ranges on KITTI-like images (losses 0..0.3, margins 0..0.1) across it.
// Each is Score(exp(Exponent(pixel)), pixel) (kAgreement has no exp), written once for double
// (the confidence) and float (RowConfidence's fast path).
template <ConfidenceSignal kSignal>
constexpr bool kUsesExp = kSignal != ConfidenceSignal::kAgreement;

// In double for the confidence itself; in float (Real = float) for RowConfidence's fast path.
template <ConfidenceSignal kSignal, typename Real = double>
inline Real Exponent(const PixelSignals& pixel) {
  switch (kSignal) {
    case ConfidenceSignal::kMargin:
      return -pixel.margin / Real(0.02);
    case ConfidenceSignal::kIdentityMargin:
      return -pixel.identity_margin / Real(0.03);
    case ConfidenceSignal::kHoleMargin:
      return -pixel.hole_margin / Real(0.02);
    case ConfidenceSignal::kAgreement:
      return Real(0);
    default:  // kLoss, kCombined, kCombinedHole: the winner's loss
      return -pixel.loss / Real(0.1);
  }
}

// kCombinedHole raises kCombined by kHoleBonus where a hole loses to the winner (the reference
// rule keeps the hint), scaled back to [0, 1]. The bonus was chosen on the synthetic sample
// only: it lets a hint the reference rule drops outrank one it keeps when many more runs agree
// with it.
constexpr double kHoleBonus = 0.2;

// `exp` is exp(Exponent<kSignal>(pixel)).
template <ConfidenceSignal kSignal, typename Real = double>
inline Real Score(Real exp, const PixelSignals& pixel, int candidates) {
  switch (kSignal) {
    case ConfidenceSignal::kLoss:
      return exp;
    case ConfidenceSignal::kMargin:
      return Real(1) - exp;
    case ConfidenceSignal::kIdentityMargin:
    case ConfidenceSignal::kHoleMargin:
      return Real(1) / (Real(1) + exp);
    case ConfidenceSignal::kAgreement:
      return candidates > 1 ? (pixel.agreement - Real(1)) / (candidates - Real(1)) : Real(1);
    case ConfidenceSignal::kCombined:  // the agreement first, the loss within each agreement
      return (pixel.agreement - 1 + exp) / std::max(candidates, 1);
    case ConfidenceSignal::kCombinedHole: {
      const Real combined = (pixel.agreement - 1 + exp) / std::max(candidates, 1);
      return (combined + (pixel.hole_margin > 0 ? Real(kHoleBonus) : Real(0))) /
             Real(1 + kHoleBonus);
    }
  }
  return Real(0);
}

// exp(x) in float for RowConfidence's fast path, vectorisable: x clamped to [-80, 80] (NaN to
// -80), x = k ln 2 + r with |r| <= ln 2 / 2 (ln 2 in two parts), exp(r) by Cephes' degree-7
// polynomial for expf (relative error about 2e-7), times 2^k made from its exponent bits.
inline float FastExp(float x) {
  x = x > -80.f ? x : -80.f;
  x = x < 80.f ? x : 80.f;
  const float t = x * 1.44269504f;  // x / ln 2
  const int k = t < 0.f ? -static_cast<int>(0.5f - t) : static_cast<int>(t + 0.5f);
  const float kf = static_cast<float>(k);
  const float r = (x - kf * 0.693359375f) + kf * 2.12194440e-4f;
  float p = 1.9875691500e-4f;
  p = p * r + 1.3981999507e-3f;
  p = p * r + 8.3334519073e-3f;
  p = p * r + 4.1665795894e-2f;
  p = p * r + 1.6666665459e-1f;
  p = p * r + 5.0000001201e-1f;
  p = (p * r) * r + r + 1.f;
  return p * __builtin_bit_cast(float, (k + 127) << 23);
}

// How far from a rounding point (x.5 of 254 s) the fast path's 254 s must be for its rounding to
// be the exact one's: its error is below 2e-4 (exp's 2e-7 and float's rounding of s <= 1.2,
// times 254), so this leaves a margin of 5x.
constexpr float kFastPathMargin = 1e-3f;

// Per-row buffers and outputs of the confidence.
struct ConfidenceRow {
  const float* best = nullptr;
  const float* other = nullptr;      // with needs.runner_up
  const float* identity = nullptr;   // with needs.identity
  const float* hole = nullptr;       // with needs.hole
  uint8_t* agreement = nullptr;      // width counts (0 without needs.agreement)
  uint8_t* near_rounding = nullptr;  // scratch of width flags
};

// The signals kSignal reads of pixel x of `row` (the others stay 0).
template <ConfidenceSignal kSignal>
inline PixelSignals PixelOf(const ConfidenceRow& row, int x) {
  PixelSignals pixel;
  pixel.loss = row.best[x];
  if (kSignal == ConfidenceSignal::kMargin) pixel.margin = row.other[x] - pixel.loss;
  if (kSignal == ConfidenceSignal::kIdentityMargin) {
    pixel.identity_margin = row.identity[x] - pixel.loss;
  }
  if (kSignal == ConfidenceSignal::kHoleMargin || kSignal == ConfidenceSignal::kCombinedHole) {
    pixel.hole_margin = row.hole[x] - pixel.loss;
  }
  pixel.agreement = row.agreement[x];
  return pixel;
}

// The confidence 1..255 of one pixel with a hint.
template <ConfidenceSignal kSignal>
struct PixelConfidence {
  static uint8_t Function(const PixelSignals& pixel, int candidates) {
    const double exp = kUsesExp<kSignal> ? std::exp(Exponent<kSignal>(pixel)) : 0.0;
    return Quantise(Score<kSignal>(exp, pixel, candidates));
  }
};

// confidence[x] of one row from its signals, 0 where there is no hint (disparity <= 0), equal to
// PixelConfidence's: signals with an exp first take a vectorised float path, and the pixels whose
// scaled score lies within kFastPathMargin of a rounding point are then made again exactly.
// Pixels without a hint are computed too and then dropped (their signals may be inf or NaN, which
// both paths take), so that the loops have no branch.
template <ConfidenceSignal kSignal>
struct RowConfidence {
  static void Function(const ConfidenceRow& row, const int16_t* __restrict disparity, int width,
                       int count, uint8_t* __restrict confidence) {
    if (!kUsesExp<kSignal>) {  // all in double already, no library call: it vectorises
      for (int x = 0; x < width; ++x) {
        const uint8_t value = Quantise(Score<kSignal>(0.0, PixelOf<kSignal>(row, x), count));
        confidence[x] = disparity[x] > 0 ? value : 0;
      }
      return;
    }
    uint8_t* __restrict near_rounding = row.near_rounding;
    const ConfidenceRow rows = row;  // the pointers in locals, so that the loop vectorises
    for (int x = 0; x < width; ++x) {
      const PixelSignals pixel = PixelOf<kSignal>(rows, x);
      const float score =
          Score<kSignal, float>(FastExp(Exponent<kSignal, float>(pixel)), pixel, count);
      const float scaled = 254.f * (score > 0.f ? (score < 1.f ? score : 1.f) : 0.f);
      const int whole = static_cast<int>(scaled);
      const float above_half = (scaled - static_cast<float>(whole)) - 0.5f;
      const uint8_t value = static_cast<uint8_t>(1 + whole + (above_half >= 0.f ? 1 : 0));
      confidence[x] = disparity[x] > 0 ? value : 0;
      near_rounding[x] = above_half < kFastPathMargin && above_half > -kFastPathMargin;
    }
    for (int x = 0; x < width; ++x) {
      if (near_rounding[x] && disparity[x] > 0) {
        confidence[x] = PixelConfidence<kSignal>::Function(PixelOf<kSignal>(row, x), count);
      }
    }
  }
};

// Of<signal>::Function of every signal, indexed by its enumerator.
template <template <ConfidenceSignal> class Of, size_t... kSignals>
constexpr auto PerSignal(std::index_sequence<kSignals...>) {
  return std::array{&Of<static_cast<ConfidenceSignal>(kSignals)>::Function...};
}
constexpr auto kPixelConfidence =
    PerSignal<PixelConfidence>(std::make_index_sequence<kConfidenceSignalCount>{});
constexpr auto kRowConfidence =
    PerSignal<RowConfidence>(std::make_index_sequence<kConfidenceSignalCount>{});

}  // namespace

uint8_t ConfidenceFromSignals(ConfidenceSignal signal, const PixelSignals& pixel, int candidates) {
  return kPixelConfidence[static_cast<size_t>(signal)](pixel, candidates);
}

std::vector<uint8_t> ConfidenceOfRow(ConfidenceSignal signal, const RowLosses& losses,
                                     const std::vector<uint8_t>& has_hint, int candidates) {
  const size_t width = has_hint.size();
  for (size_t size : {losses.loss.size(), losses.other.size(), losses.identity.size(),
                      losses.hole.size(), losses.agreement.size()}) {
    if (size != width) throw std::invalid_argument("ConfidenceOfRow: rows of different lengths");
  }
  std::vector<uint8_t> agreement = losses.agreement, near_rounding(width), confidence(width);
  std::vector<int16_t> disparity(width);
  for (size_t x = 0; x < width; ++x) disparity[x] = has_hint[x] != 0 ? 1 : 0;
  const ConfidenceRow row{losses.loss.data(), losses.other.data(), losses.identity.data(),
                          losses.hole.data(), agreement.data(),    near_rounding.data()};
  kRowConfidence[static_cast<size_t>(signal)](row, disparity.data(), static_cast<int>(width),
                                              candidates, confidence.data());
  return confidence;
}

std::string ConfidenceScale(ConfidenceSignal signal) {
  const std::string common =
      "0 = no hint; 1..255 = 1 + round(254 * s), higher = more likely right, where s = ";
  switch (signal) {
    case ConfidenceSignal::kLoss:
      return common + "exp(-loss / 0.1) of the winner's reprojection loss";
    case ConfidenceSignal::kMargin:
      return common + "1 - exp(-m / 0.02), m = lowest loss of another disparity minus the winner's";
    case ConfidenceSignal::kIdentityMargin:
      return common + "1 / (1 + exp(-m / 0.03)), m = unwarped loss minus the winner's";
    case ConfidenceSignal::kHoleMargin:
      return common +
             "1 / (1 + exp(-h / 0.02)), h = lowest loss of a candidate without a disparity (the "
             "reference's corner colour) minus the winner's";
    case ConfidenceSignal::kAgreement:
      return common + "(a - 1) / (n - 1), a of the n sweep runs within 1 px of the winner";
    case ConfidenceSignal::kCombined:
      return common +
             "(a - 1 + exp(-loss / 0.1)) / n: a of the n sweep runs within 1 px of the winner, "
             "loss the winner's reprojection loss";
    case ConfidenceSignal::kCombinedHole:
      return common +
             "(c + 0.2 [h > 0]) / 1.2: c the combined s ((a - 1 + exp(-loss / 0.1)) / n), h the "
             "lowest loss of a candidate without a disparity minus the winner's";
  }
  return common;
}

namespace {

// What the chosen confidence needs from the sweep beyond the winner's loss (all of it for the
// signals).
struct ConfidenceNeeds {
  bool any = false;        // a confidence is made at all
  bool runner_up = false;  // the lowest loss of another disparity (margin)
  bool identity = false;   // the unwarped loss (identity margin), one extra loss pass
  bool hole = false;       // the lowest loss of a hole candidate (hole margin)
  bool agreement = false;  // the runs within 1 px of the winner
};

ConfidenceNeeds NeedsOf(const FusionOptions& options) {
  ConfidenceNeeds needs;
  needs.any =
      options.keep_confidence || options.keep_signals || options.hole_rule == HoleRule::kConfidence;
  needs.hole = options.keep_reference_rule;
  if (!needs.any) return needs;
  const ConfidenceSignal signal = options.confidence_signal;
  needs.runner_up = options.keep_signals || signal == ConfidenceSignal::kMargin;
  needs.identity = options.keep_signals || signal == ConfidenceSignal::kIdentityMargin;
  needs.hole = needs.hole || options.keep_signals || signal == ConfidenceSignal::kHoleMargin ||
               signal == ConfidenceSignal::kCombinedHole;
  needs.agreement = options.keep_signals || signal == ConfidenceSignal::kAgreement ||
                    signal == ConfidenceSignal::kCombined ||
                    signal == ConfidenceSignal::kCombinedHole;
  return needs;
}

// The confidence of row y of `hint` (0 where no hint) and, if asked, its signals; under the
// confidence rule, the pixels below the minimum lose their hint. Returns the hints dropped.
size_t ConfidenceOfHintRow(const fusion_kernels::Kernels& kernels, const FusionInputs& inputs,
                           const std::vector<FusionCandidate>& candidates,
                           const ConfidenceNeeds& needs, int y, const ConfidenceRow& row,
                           FusedHint* hint) {
  const int width = inputs.camera.width;
  const int count = static_cast<int>(candidates.size());
  const FusionOptions& options = inputs.options;
  int16_t* disparity = hint->disparity.ptr<int16_t>(y);
  uint8_t* setting = hint->setting.ptr<uint8_t>(y);
  uint8_t* confidence = hint->confidence.ptr<uint8_t>(y);
  std::fill_n(row.agreement, width, 0);
  if (needs.agreement) {
    for (const FusionCandidate& candidate : candidates) {
      kernels.agreement_row(candidate.disparity.ptr<int16_t>(y), disparity, width, row.agreement);
    }
  }
  kRowConfidence[static_cast<size_t>(options.confidence_signal)](row, disparity, width, count,
                                                                 confidence);
  if (options.keep_signals) {
    float* loss = hint->signals.loss.ptr<float>(y);
    float* margin = hint->signals.margin.ptr<float>(y);
    float* identity_margin = hint->signals.identity_margin.ptr<float>(y);
    float* hole_margin = hint->signals.hole_margin.ptr<float>(y);
    uint8_t* agreement = hint->signals.agreement.ptr<uint8_t>(y);
    for (int x = 0; x < width; ++x) {
      if (disparity[x] <= 0) continue;
      loss[x] = row.best[x];
      margin[x] = row.other[x] - row.best[x];
      identity_margin[x] = row.identity[x] - row.best[x];
      hole_margin[x] = row.hole[x] - row.best[x];
      agreement[x] = row.agreement[x];
    }
  }
  size_t dropped = 0;
  if (options.hole_rule == HoleRule::kConfidence) {
    for (int x = 0; x < width; ++x) {
      if (disparity[x] <= 0 || confidence[x] >= options.min_confidence) continue;
      disparity[x] = 0;
      setting[x] = kHoleSetting;
      confidence[x] = 0;
      ++dropped;
    }
  }
  return dropped;
}

}  // namespace

struct FusionWorkspace::Buffers {
  PaddedPlanes base, lookup, warped;
  BaseStatistics stats;
  PixelRays rays;
  cv::Mat best_loss, best_index;
  cv::Mat other_loss, winner_raw;  // for the confidence: see Kernels::score_row
  cv::Mat identity_loss;
  cv::Mat hole_loss;  // for the hole margin
  std::vector<float> loss, loss_scratch, sample_x, sample_y;
  std::vector<uint8_t> column_differs, agreement;
  std::vector<uint8_t> near_rounding;
  std::vector<Span> spans;
};

FusionWorkspace::FusionWorkspace() : buffers_(std::make_unique<Buffers>()) {}
FusionWorkspace::~FusionWorkspace() = default;

FusedHint FuseCandidates(const FusionInputs& inputs,
                         const std::vector<FusionCandidate>& candidates) {
  FusionWorkspace workspace;
  return FuseCandidates(inputs, candidates, &workspace);
}

FusedHint FuseCandidates(const FusionInputs& inputs, const std::vector<FusionCandidate>& candidates,
                         FusionWorkspace* workspace) {
  const int width = inputs.camera.width, height = inputs.camera.height;
  if (inputs.base_rgb.size() != cv::Size(width, height) ||
      inputs.lookup_rgb.size() != inputs.base_rgb.size() || inputs.base_rgb.type() != CV_8UC3 ||
      inputs.lookup_rgb.type() != CV_8UC3) {
    throw std::invalid_argument("fusion needs two 8-bit RGB images of the camera's size");
  }
  if (candidates.size() >= kHoleSetting) {
    throw std::invalid_argument("fusion takes at most 254 candidates");
  }
  for (const FusionCandidate& candidate : candidates) {
    if (candidate.disparity.size() != inputs.base_rgb.size() ||
        candidate.disparity.type() != CV_16SC1) {
      throw std::invalid_argument("fusion candidates must be CV_16SC1 of the image size");
    }
  }

  const fusion_kernels::Kernels& kernels = fusion_kernels::KernelsFor(inputs.options.kernels);
  FusionWorkspace::Buffers& b = *workspace->buffers_;
  const PaddedPlanes& base = b.base;
  ToUnitPlanes(kernels, inputs.base_rgb, &b.base);
  ToUnitPlanes(kernels, inputs.lookup_rgb, &b.lookup);
  ComputeBaseStatistics(kernels, base, width, height, &b.stats);
  const BaseStatistics& stats = b.stats;
  UpdatePixelRays(inputs.inverse_intrinsics, width, height, &b.rays);
  const fusion_kernels::WarpGeometry geometry = WarpGeometryOf(inputs.camera, inputs.side);

  cv::Mat& best_loss = b.best_loss;
  cv::Mat& best_index = b.best_index;
  best_loss.create(height, width, CV_32F);
  best_loss.setTo(std::numeric_limits<float>::infinity());
  best_index.create(height, width, CV_8U);
  best_index.setTo(kHoleSetting);
  PaddedPlanes& warped = b.warped;
  warped.Resize(width, height);
  std::vector<float>&loss = b.loss, &scratch = b.loss_scratch, &sample_x = b.sample_x,
  &sample_y = b.sample_y;
  loss.resize(width);
  scratch.resize(6 * static_cast<size_t>(width));
  sample_x.resize(width);
  sample_y.resize(width);
  b.column_differs.resize(width);
  std::vector<Span>& spans = b.spans;
  const ConfidenceNeeds needs = NeedsOf(inputs.options);
  if (needs.runner_up) {
    b.other_loss.create(height, width, CV_32F);
    b.other_loss.setTo(std::numeric_limits<float>::infinity());
    b.winner_raw.create(height, width, CV_16S);
    b.winner_raw.setTo(kNoWinner);
  }
  if (needs.identity) {  // the other image unwarped, against the base image
    b.identity_loss.create(height, width, CV_32F);
    for (int y = 0; y < height; ++y) {
      PhotometricLossRow(kernels, b.lookup, base, stats, y, 0, width, width, scratch,
                         b.identity_loss.ptr<float>(y));
    }
  }
  if (needs.hole) {
    b.hole_loss.create(height, width, CV_32F);
    b.hole_loss.setTo(std::numeric_limits<float>::infinity());
  }
  // With holes competing too, the skip of SpansThatDiffer stays exact: a later candidate whose
  // 3x3 window of disparities equals its predecessor's has the same loss and loses the tie.
  const bool holes_compete = inputs.options.hole_rule == HoleRule::kReference;
  for (size_t k = 0; k < candidates.size(); ++k) {
    const cv::Mat& disparity = candidates[k].disparity;
    const cv::Mat* previous = k > 0 ? &candidates[k - 1].disparity : nullptr;
    Warp(kernels, geometry, b.rays, b.lookup, disparity, previous, sample_x, sample_y, &warped);
    for (int y = 0; y < height; ++y) {
      if (previous != nullptr) {
        SpansThatDiffer(disparity, *previous, y, b.column_differs, &spans);
      } else {
        spans.assign(1, {0, width});
      }
      const int16_t* raw = disparity.ptr<int16_t>(y);
      float* best = best_loss.ptr<float>(y);
      uint8_t* index = best_index.ptr<uint8_t>(y);
      float* other = needs.runner_up ? b.other_loss.ptr<float>(y) : nullptr;
      int16_t* winner = needs.runner_up ? b.winner_raw.ptr<int16_t>(y) : nullptr;
      float* hole = needs.hole ? b.hole_loss.ptr<float>(y) : nullptr;
      for (const auto& [begin, end] : spans) {
        PhotometricLossRow(kernels, warped, base, stats, y, begin, end, width, scratch,
                           loss.data());
        // A skipped pixel repeats its predecessor's raw value and loss: the hole's minimum holds.
        kernels.score_row(raw, loss.data(), begin, end, holes_compete, static_cast<uint8_t>(k),
                          best, index, winner, other, hole);
      }
    }
  }

  FusedHint hint;
  hint.disparity.create(height, width, CV_16SC1);
  hint.setting.create(height, width, CV_8UC1);
  if (needs.any) {
    hint.confidence.create(height, width, CV_8UC1);
    b.agreement.resize(width);
    b.near_rounding.resize(width);
  }
  if (inputs.options.keep_signals) {
    hint.signals.loss = cv::Mat::zeros(height, width, CV_32F);
    hint.signals.margin = cv::Mat::zeros(height, width, CV_32F);
    hint.signals.identity_margin = cv::Mat::zeros(height, width, CV_32F);
    hint.signals.hole_margin = cv::Mat::zeros(height, width, CV_32F);
    hint.signals.agreement = cv::Mat::zeros(height, width, CV_8U);
  }
  if (inputs.options.keep_reference_rule) hint.reference_keeps.create(height, width, CV_8UC1);
  size_t filled = 0;
  // Per candidate, its row of disparities and its setting.
  std::vector<const int16_t*> rows(candidates.size());
  std::vector<uint8_t> settings(candidates.size());
  for (size_t k = 0; k < candidates.size(); ++k) settings[k] = candidates[k].setting;
  const int count = static_cast<int>(candidates.size());
  for (int y = 0; y < height; ++y) {
    for (size_t k = 0; k < candidates.size(); ++k) {
      rows[k] = candidates[k].disparity.ptr<int16_t>(y);
    }
    // A pixel no candidate won (kHoleSetting) or that a hole won (reference rule) gets no hint.
    filled += kernels.hint_row(rows.data(), settings.data(), count, best_index.ptr<uint8_t>(y),
                               width, kHoleSetting, kZeroDisparityHole,
                               hint.disparity.ptr<int16_t>(y), hint.setting.ptr<uint8_t>(y));
    if (inputs.options.keep_reference_rule) {
      const int16_t* disparity = hint.disparity.ptr<int16_t>(y);
      const float* best = best_loss.ptr<float>(y);
      const float* hole = b.hole_loss.ptr<float>(y);
      uint8_t* keeps = hint.reference_keeps.ptr<uint8_t>(y);
      for (int x = 0; x < width; ++x) keeps[x] = disparity[x] > 0 && hole[x] > best[x];
    }
    if (needs.any) {
      ConfidenceRow row;
      row.best = best_loss.ptr<float>(y);
      row.other = needs.runner_up ? b.other_loss.ptr<float>(y) : nullptr;
      row.identity = needs.identity ? b.identity_loss.ptr<float>(y) : nullptr;
      row.hole = needs.hole ? b.hole_loss.ptr<float>(y) : nullptr;
      row.agreement = b.agreement.data();
      row.near_rounding = b.near_rounding.data();
      filled -= ConfidenceOfHintRow(kernels, inputs, candidates, needs, y, row, &hint);
    }
  }
  if (!inputs.options.keep_confidence) hint.confidence.release();
  hint.coverage = static_cast<double>(filled) / (static_cast<double>(width) * height);
  return hint;
}

}  // namespace depth_hints
