// The fusion's choices, without OpenCV (the store includes this header): the hole rules, the
// confidence signals, the options of one fusion and the values a hint gives a pixel without one.
// Plain values: safe to share between threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "util/closed_set.h"
#include "util/cpu_features.h"

namespace depth_hints {

// The setting value of a pixel without a hint.
constexpr uint8_t kHoleSetting = 255;
// The disparity of a pixel without a hint whose winning setting found disparity exactly 0; every
// other pixel without a hint is 0. The reference writes the depth of the first as +0.0 and of
// the others (SGBM's "no disparity", raw -16) as -0.0.
constexpr int16_t kZeroDisparityHole = -1;

// Candidates without a disparity at a pixel (raw <= 0, "holes") are warped as the reference
// warps depth 0: to the lookup image's corner (row 0; column 0 for a left base image, W-1 for
// a right one).
enum class HoleRule {
  kReference,  // holes compete with that corner loss, as in the reference; a winning hole = no hint
  kNeverWin,   // holes never win; no hint only where no candidate has a disparity
  kConfidence,  // as kNeverWin, then no hint where the confidence is below a threshold
  // The fusion as kNeverWin; the pipeline then keeps the hints that pass the left-right check or
  // are confident (fusion/cross_check.h).
  kCrossCheck,
};

// What FusedHint::confidence is made from (see ConfidenceSignals).
enum class ConfidenceSignal {
  kLoss,
  kMargin,
  kIdentityMargin,
  kHoleMargin,
  kAgreement,
  kCombined,
  kCombinedHole,  // kCombined, raised where a hole loses (where the reference rule keeps the hint)
};
// How many signals there are (the last enumerator + 1).
constexpr size_t kConfidenceSignalCount = static_cast<size_t>(ConfidenceSignal::kCombinedHole) + 1;

// The registries (util/closed_set.h): "reference", "never-win", "confidence", "cross-check";
// "loss", "margin", "identity-margin", "hole-margin", "agreement", "combined", "combined-hole".
template <>
const Registry<HoleRule>& RegistryOf<HoleRule>();
template <>
const Registry<ConfidenceSignal>& RegistryOf<ConfidenceSignal>();

// A hole rule with its parameters: what a fusion applies and a store records (store_schema.cc
// writes and reads it, as the root attributes hole_rule and confidence_threshold).
struct HolePolicy {
  HoleRule rule = HoleRule::kReference;
  // kConfidence: no hint where the confidence (1..255) is below this; kCrossCheck: where the
  // cross-check confidence is (fusion/cross_check.h).
  int min_confidence = 0;
};
// Whether candidates without a disparity compete in the argmin: all that a rule decides before
// it (the fusion applies the rest in one step after it).
bool HolesCompete(HoleRule rule);
// Whether the rule needs the confidence of every hint (and takes min_confidence).
bool NeedsConfidence(HoleRule rule);
// `policy` with the parameters its rule does not use at 0: as a store records it.
HolePolicy RecordedHolePolicy(const HolePolicy& policy);

// The threshold of the confidence rule (on the kCombinedHole scale), chosen on the synthetic
// sample as the highest that keeps as many pixels as the reference rule there
// (docs/hint-modes.md).
constexpr int kDefaultMinConfidence = 70;

// The choices of a fusion besides its inputs.
struct FusionOptions {
  HolePolicy holes{};
  ConfidenceSignal confidence_signal = ConfidenceSignal::kCombinedHole;
  bool keep_confidence = false;          // fill FusedHint::confidence
  bool keep_signals = false;             // fill FusedHint::signals (needs keep_confidence)
  bool keep_reference_rule = false;      // fill FusedHint::reference_keeps
  KernelIsa kernels = KernelIsa::kBest;  // which copy of the arithmetic runs (the same bits)
};

}  // namespace depth_hints
