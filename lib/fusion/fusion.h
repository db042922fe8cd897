// Fuses the candidate disparities of a sweep into one hint: per pixel, the candidate whose
// warp of the other image best reproduces the base image under 0.85*(1-SSIM)/2 + 0.15*L1,
// with the reference's float32 arithmetic (grid_sample align_corners=True, border padding,
// 3x3 SSIM with reflect-101 padding). What a pixel gets when a candidate without a disparity
// (a hole) has the lowest loss is the HoleRule's choice.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dataset/hint_camera.h"
#include "dataset/image_id.h"

namespace depth_hints {

// The setting value of a pixel without a hint.
constexpr uint8_t kHoleSetting = 255;

// Candidates without a disparity at a pixel (raw <= 0, "holes") are warped as the reference
// warps depth 0: to the lookup image's corner (row 0; column 0 for a left base image, W-1 for
// a right one).
enum class HoleRule {
  kReference,  // holes compete with that corner loss, as in the reference; a winning hole = no hint
  kNeverWin,   // holes never win; no hint only where no candidate has a disparity
};

// "reference", "never-win"; and back (nullopt for another name).
const char* HoleRuleName(HoleRule rule);
std::optional<HoleRule> ParseHoleRule(const std::string& name);

// The choices of a fusion besides its inputs.
struct FusionOptions {
  HoleRule hole_rule = HoleRule::kReference;
};

struct FusionCandidate {
  cv::Mat disparity;  // CV_16SC1 raw SGBM output (1/16 px) in the base view; <= 0 = no disparity
  uint8_t setting = 0;  // sweep setting index reported for pixels this candidate wins
};

struct FusedHint {
  cv::Mat disparity;  // CV_16SC1, the winner's raw disparity; 0 where no candidate had one
  cv::Mat setting;    // CV_8UC1, the winner's setting; kHoleSetting where no candidate had one
  double coverage = 0.0;  // share of pixels with a hint
};

struct FusionInputs {
  cv::Mat base_rgb;    // CV_8UC3 RGB image whose hint is made
  cv::Mat lookup_rgb;  // CV_8UC3 RGB other image of the pair, same size
  Side side = Side::kLeft;  // kLeft: the lookup camera is to the right of the base camera
  HintCamera camera;   // at the image size
  std::array<float, 9> inverse_intrinsics{};  // as HintCamera::InverseIntrinsics()
  FusionOptions options;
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
