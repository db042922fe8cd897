#include "fusion/fusion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "fusion/confidence_row.h"
#include "fusion/fusion_kernels.h"
#include "fusion/fusion_warp.h"

// The argmin over the candidates and the hint it makes; the warp and loss are in fusion_warp.cc,
// the confidence in confidence.cc, the per-row arithmetic in fusion_kernels.cc (one copy per
// instruction set). All follow the same float32 recipe (-ffp-contract=off).

namespace depth_hints {

namespace fusion_kernels {

const Kernels& KernelsFor(KernelIsa isa) {
  return KernelCopy(isa, baseline::kKernels, DEPTH_HINTS_AVX2_COPY(avx2::kKernels));
}

}  // namespace fusion_kernels

using fusion_internal::BaseStatistics;
using fusion_internal::ComputeBaseStatistics;
using fusion_internal::ConfidenceNeeds;
using fusion_internal::ConfidenceOfHintRow;
using fusion_internal::ConfidenceRow;
using fusion_internal::NeedsOf;
using fusion_internal::PaddedPlanes;
using fusion_internal::PhotometricLossRow;
using fusion_internal::PixelRays;
using fusion_internal::Span;
using fusion_internal::SpansThatDiffer;
using fusion_internal::ToUnitPlanes;
using fusion_internal::UpdatePixelRays;
using fusion_internal::Warp;
using fusion_internal::WarpGeometryOf;

namespace {

// The winner's disparity before any candidate was scored.
constexpr int16_t kNoWinner = std::numeric_limits<int16_t>::min();

// The hole rule's step after the argmin on row `y` of `hint` (its confidence made, where the
// rule needs it): the hints the rule drops lose their disparity, setting and confidence. The
// argmin took only HolesCompete from the rule. Returns the hints dropped.
size_t ApplyHolePolicy(const HolePolicy& policy, int y, FusedHint* hint) {
  switch (policy.rule) {
    case HoleRule::kReference:  // a winning hole is no hint already (Kernels::hint_row)
    case HoleRule::kNeverWin:
    case HoleRule::kCrossCheck:  // the pipeline's step after both views (fusion/cross_check.h)
      return 0;
    case HoleRule::kConfidence:
      break;
  }
  int16_t* disparity = hint->disparity.ptr<int16_t>(y);
  uint8_t* setting = hint->setting.ptr<uint8_t>(y);
  uint8_t* confidence = hint->confidence.ptr<uint8_t>(y);
  size_t dropped = 0;
  for (int x = 0; x < hint->disparity.cols; ++x) {
    if (disparity[x] <= 0 || confidence[x] >= policy.min_confidence) continue;
    disparity[x] = 0;
    setting[x] = kHoleSetting;
    confidence[x] = 0;
    ++dropped;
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
  const bool holes_compete = HolesCompete(inputs.options.holes.rule);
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
      ConfidenceOfHintRow(kernels, inputs, candidates, needs, y, row, &hint);
    }
    filled -= ApplyHolePolicy(inputs.options.holes, y, &hint);
  }
  if (!inputs.options.keep_confidence) hint.confidence.release();
  hint.coverage = static_cast<double>(filled) / (static_cast<double>(width) * height);
  return hint;
}

}  // namespace depth_hints
