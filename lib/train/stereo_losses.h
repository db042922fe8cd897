// Stereo self-supervision of the depth network and the Depth Hints losses (Watson et al. 2019):
// warping the other view with a depth map, the DSSIM + L1 reprojection loss, identity
// automasking, edge-aware smoothness and the log-L1 hint term.
//
// Images are B x 3 x H x W RGB in [0, 1]; depths and per-pixel losses are B x 1 x H x W. Depth
// is in the hints' units: the reference camera (fx = 0.58 W) with a baseline of 0.1.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "dataset/hint_camera.h"

namespace depth_hints {

// Samples `source` (the other view) at the base-view pixels that `depth` (base view) projects
// to under the stereo transform translating by `baseline` along x (B values: monodepth2's
// stereo_T[0, 3], -0.1 for a left base image, +0.1 for a right one, negated when flipped).
// Bilinear, border padding, align_corners = true (the hints' convention). Depth must be > 0.
torch::Tensor WarpFromOtherView(const torch::Tensor& source, const torch::Tensor& depth,
                                const torch::Tensor& baseline, const HintCamera& camera);

// Per-channel SSIM term clamp((1 - SSIM) / 2, 0, 1) over 3x3 windows of the reflect-padded
// images (monodepth2's SSIM layer), B x C x H x W.
torch::Tensor SsimTerm(const torch::Tensor& x, const torch::Tensor& y);
// 0.85 * mean_c SsimTerm + 0.15 * mean_c |x - y|, B x 1 x H x W.
torch::Tensor ReprojectionLoss(const torch::Tensor& predicted, const torch::Tensor& target);
// monodepth2's edge-aware smoothness of a disparity map, normalised by its mean, weighted by the
// image gradients: mean |dx d| e^-|dx I| + mean |dy d| e^-|dy I| (a scalar).
torch::Tensor SmoothnessLoss(const torch::Tensor& disparity, const torch::Tensor& image);
// Which pixels the Depth Hints loss trains with the reprojection loss and with the hint term.
enum class HintMaskRule {
  // The hint term where the hint is valid (depth > 0) and its reprojection loss is strictly lower
  // than the prediction's; the reprojection loss where the prediction's is <= the identity's.
  kOurs,
  // The reference trainer's (trainer.py compute_loss_masks): per pixel the first minimum of
  // [prediction, identity, hint + 1000 * (hint invalid)] reprojection losses; the reprojection
  // loss where it is not the identity, the hint term where it is the hint. Without automasking,
  // of [prediction, hint + 1000 * (hint invalid)]: reprojection everywhere, hint where it wins.
  kReference,
};
// "ours", "reference"; parsing throws std::invalid_argument.
std::string HintMaskRuleName(HintMaskRule rule);
HintMaskRule ParseHintMaskRule(const std::string& name);

// Float 0/1 masks, B x 1 x H x W.
struct LossMasks {
  torch::Tensor reprojection, hint;
};
// The masks of the Depth Hints loss from per-pixel reprojection losses (B x 1 x H x W each) and
// the hint depth (0 = no hint). `identity` is undefined without automasking.
LossMasks DepthHintsMasks(HintMaskRule rule, const torch::Tensor& predicted_reprojection,
                          const torch::Tensor& identity, const torch::Tensor& hint_reprojection,
                          const torch::Tensor& hint);
// sum(log(1 + |hint - depth|) * mask) / (sum(mask) + 1e-7), a scalar.
torch::Tensor HintTerm(const torch::Tensor& depth, const torch::Tensor& hint,
                       const torch::Tensor& mask);

enum class LossKind {
  kPhotometric,      // reprojection loss only (with automasking)
  kDepthHints,       // reprojection + hint term where the hint reprojects better (the paper's loss)
  kProxySupervised,  // l_ps: the hint term at every valid hint pixel, no reprojection loss
  kSum,              // l_sum: reprojection + hint term at every valid hint pixel
};
// "photometric", "depth-hints", "l_ps", "l_sum"; parsing throws std::invalid_argument.
std::string LossKindName(LossKind kind);
LossKind ParseLossKind(const std::string& name);
bool UsesHints(LossKind kind);

struct LossOptions {
  LossKind kind = LossKind::kDepthHints;
  bool automask = true;                     // identity automasking of the reprojection loss
  double smoothness = 0.0;                  // weight of SmoothnessLoss at scale 0, halved per scale
  HintMaskRule mask = HintMaskRule::kOurs;  // the masks of kDepthHints
};

// One training batch as the losses see it (all un-augmented, flipped together).
struct StereoBatch {
  torch::Tensor target;    // the base view
  torch::Tensor source;    // the other view
  torch::Tensor baseline;  // B: stereo_T[0, 3]
  torch::Tensor hint;      // B x 1 x H x W hint depth at the training resolution, 0 = no hint
  torch::Tensor thin;      // B x 1 x H x W, 1 on thin structures (synthetic data), or undefined
};

struct LossTerms {
  torch::Tensor total;         // what is optimised: the mean over scales of the terms below
  torch::Tensor reprojection;  // masked mean reprojection loss (logged also when not optimised)
  torch::Tensor hint;          // hint term (0 for kPhotometric)
  torch::Tensor smoothness;
  // Scale 0: pixels where the hint term applied, and pixels with a valid hint (counts).
  torch::Tensor hint_used_pixels, hint_valid_pixels;
  // The same on thin-structure pixels (0 when the batch has no thin mask).
  torch::Tensor thin_hint_used_pixels, thin_hint_valid_pixels;
};

// The loss of the network's sigmoid disparities (kNumScales, scale s at 1/2^s), each upsampled
// to the full resolution (bilinear, align_corners = false) before warping, as monodepth2 does.
// The identity loss gets torch::randn * 1e-5 to break ties (torch's global generator).
LossTerms ComputeLosses(const std::vector<torch::Tensor>& sigmoid_disparities,
                        const StereoBatch& batch, const HintCamera& camera,
                        const LossOptions& options);

}  // namespace depth_hints
