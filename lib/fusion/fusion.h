// Fuses the candidate disparities of a sweep into one hint: per pixel, the candidate whose
// warp of the other image best reproduces the base image under 0.85*(1-SSIM)/2 + 0.15*L1,
// with the reference's float32 arithmetic (grid_sample align_corners=True, border padding,
// 3x3 SSIM with reflect-101 padding). What a pixel gets when a candidate without a disparity
// (a hole) has the lowest loss is the HoleRule's choice.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dataset/hint_camera.h"
#include "dataset/image_id.h"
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

// "reference", "never-win", "confidence", "cross-check"; and back (nullopt for another name).
const char* HoleRuleName(HoleRule rule);
std::optional<HoleRule> ParseHoleRule(const std::string& name);
// "loss", "margin", "identity-margin", "hole-margin", "agreement", "combined", "combined-hole";
// and back.
const char* ConfidenceSignalName(ConfidenceSignal signal);
std::optional<ConfidenceSignal> ParseConfidenceSignal(const std::string& name);

// The threshold of the confidence rule (on the kCombinedHole scale), chosen on the synthetic
// sample as the highest that keeps as many pixels as the reference rule there
// (docs/hint-modes.md).
constexpr int kDefaultMinConfidence = 70;

// The choices of a fusion besides its inputs.
struct FusionOptions {
  HoleRule hole_rule = HoleRule::kReference;
  ConfidenceSignal confidence_signal = ConfidenceSignal::kCombinedHole;
  uint8_t min_confidence = 0;            // kConfidence: no hint where the confidence is below this
  bool keep_confidence = false;          // fill FusedHint::confidence
  bool keep_signals = false;             // fill FusedHint::signals (needs keep_confidence)
  bool keep_reference_rule = false;      // fill FusedHint::reference_keeps
  KernelIsa kernels = KernelIsa::kBest;  // which copy of the arithmetic runs (the same bits)
};

struct FusionCandidate {
  cv::Mat disparity;    // CV_16SC1 raw SGBM output (1/16 px) in the base view; <= 0 = no disparity
  uint8_t setting = 0;  // sweep setting index reported for pixels this candidate wins
};

// What the sweep says about a pixel's winner (where it has a hint; 0 elsewhere).
struct ConfidenceSignals {
  cv::Mat loss;             // CV_32F the winner's loss
  cv::Mat margin;           // CV_32F lowest loss of a candidate of another disparity (a hole
                            // counting as one) minus the winner's; +inf without one
  cv::Mat identity_margin;  // CV_32F loss of the unwarped other image minus the winner's
  cv::Mat hole_margin;      // CV_32F lowest loss of a hole candidate (the reference's corner
                            // colour) minus the winner's; +inf without one; < 0 where the
                            // reference rule gives no hint
  cv::Mat agreement;        // CV_8U candidates with a disparity within 1 px of the winner's
};

// One pixel's ConfidenceSignals.
struct PixelSignals {
  float loss = 0, margin = 0, identity_margin = 0, hole_margin = 0;
  int agreement = 0;
};

struct FusedHint {
  cv::Mat disparity;      // CV_16SC1, the winner's raw disparity; 0 or kZeroDisparityHole: none
  cv::Mat setting;        // CV_8UC1, the winner's setting; kHoleSetting where no hint
  double coverage = 0.0;  // share of pixels with a hint
  // With FusionOptions::keep_confidence, CV_8UC1: 0 where no hint, else 1..255, higher = more
  // likely right (ConfidenceFromSignals of the chosen signal); empty otherwise.
  cv::Mat confidence{};
  ConfidenceSignals signals{};  // with FusionOptions::keep_signals
  // With FusionOptions::keep_reference_rule, CV_8UC1: 1 where the hint has a disparity and the
  // lowest hole loss is above the winner's (where the reference rule keeps it), else 0.
  cv::Mat reference_keeps{};
};

// The confidence 1..255 of a pixel with a hint from its signals, for `candidates` candidates:
// a fixed monotone map of one signal (kCombined, kCombinedHole: see fusion.cc), so that a higher
// value means a hint more likely right. kConfidenceScale says the same in words, for the store.
uint8_t ConfidenceFromSignals(ConfidenceSignal signal, const PixelSignals& pixel, int candidates);
// One line: what a confidence value of `signal` means.
std::string ConfidenceScale(ConfidenceSignal signal);

// The losses the fusion tracks per pixel of a row (ConfidenceSignals' margins are their
// differences to `loss`), and the agreement counts.
struct RowLosses {
  std::vector<float> loss, other, identity, hole;
  std::vector<uint8_t> agreement;
};
// The fusion's own row pass of the confidence (a float fast path, made exact near rounding
// points): 0 where has_hint is 0, else ConfidenceFromSignals of {loss, other - loss,
// identity - loss, hole - loss, agreement}. All vectors of one length.
std::vector<uint8_t> ConfidenceOfRow(ConfidenceSignal signal, const RowLosses& row,
                                     const std::vector<uint8_t>& has_hint, int candidates);

struct FusionInputs {
  cv::Mat base_rgb;         // CV_8UC3 RGB image whose hint is made
  cv::Mat lookup_rgb;       // CV_8UC3 RGB other image of the pair, same size
  Side side = Side::kLeft;  // kLeft: the lookup camera is to the right of the base camera
  HintCamera camera;        // at the image size
  std::array<float, 9> inverse_intrinsics{};  // as HintCamera::InverseIntrinsics()
  FusionOptions options{};
};

// Buffers that FuseCandidates reuses between calls (fresh large allocations cost more than
// the fusion itself here). Use one per thread.
class FusionWorkspace {
 public:
  FusionWorkspace();
  ~FusionWorkspace();

 private:
  friend FusedHint FuseCandidates(const FusionInputs&, const std::vector<FusionCandidate>&,
                                  FusionWorkspace*);
  struct Buffers;
  std::unique_ptr<Buffers> buffers_;
};

// Candidates are tried in order; on equal loss the earlier one wins.
FusedHint FuseCandidates(const FusionInputs& inputs, const std::vector<FusionCandidate>& candidates,
                         FusionWorkspace* workspace);
// The same with a workspace of its own.
FusedHint FuseCandidates(const FusionInputs& inputs,
                         const std::vector<FusionCandidate>& candidates);

}  // namespace depth_hints
