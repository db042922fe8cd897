#include "fusion/confidence.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "fusion/confidence_row.h"

// The same float32 recipe as fusion_kernels.cc (-ffp-contract=off).

namespace depth_hints {

using fusion_internal::ConfidenceRow;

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

namespace fusion_internal {

ConfidenceNeeds NeedsOf(const FusionOptions& options) {
  ConfidenceNeeds needs;
  needs.any =
      options.keep_confidence || options.keep_signals || NeedsConfidence(options.holes.rule);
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
void ConfidenceOfHintRow(const fusion_kernels::Kernels& kernels, const FusionInputs& inputs,
                         const std::vector<FusionCandidate>& candidates,
                         const ConfidenceNeeds& needs, int y, const ConfidenceRow& row,
                         FusedHint* hint) {
  const int width = inputs.camera.width;
  const int count = static_cast<int>(candidates.size());
  const FusionOptions& options = inputs.options;
  int16_t* disparity = hint->disparity.ptr<int16_t>(y);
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
}

}  // namespace fusion_internal

}  // namespace depth_hints
