// Fuses the candidate disparities of a sweep into one hint: per pixel, the candidate whose
// warp of the other image best reproduces the base image under 0.85*(1-SSIM)/2 + 0.15*L1,
// with the reference's float32 arithmetic (grid_sample align_corners=True, border padding,
// 3x3 SSIM with reflect-101 padding). What a pixel gets when a candidate without a disparity
// (a hole) has the lowest loss is the HoleRule's choice. FuseCandidates may run on many
// threads at once, each with a FusionWorkspace of its own.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "dataset/hint_camera.h"
#include "dataset/image_id.h"
#include "fusion/confidence.h"
#include "fusion/fusion_options.h"

namespace depth_hints {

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
