#include "train/stereo_losses.h"

#include <stdexcept>

#include "train/depth_network.h"

namespace depth_hints {
namespace {

namespace F = torch::nn::functional;

torch::Tensor BoxMean3x3(const torch::Tensor& x) {
  return F::avg_pool2d(x, F::AvgPool2dFuncOptions(3).stride(1));
}

torch::Tensor ReflectPad1(const torch::Tensor& x) {
  return F::pad(x, F::PadFuncOptions({1, 1, 1, 1}).mode(torch::kReflect));
}

torch::Tensor UpsampleTo(const torch::Tensor& x, int height, int width) {
  return F::interpolate(x, F::InterpolateFuncOptions()
                               .size(std::vector<int64_t>{height, width})
                               .mode(torch::kBilinear)
                               .align_corners(false));
}

}  // namespace

torch::Tensor WarpFromOtherView(const torch::Tensor& source, const torch::Tensor& depth,
                                const torch::Tensor& baseline, const HintCamera& camera) {
  const int64_t batch = depth.size(0), height = depth.size(2), width = depth.size(3);
  const auto options = depth.options();
  const torch::Tensor x = torch::arange(width, options).view({1, 1, 1, width});
  const torch::Tensor y = torch::arange(height, options).view({1, 1, height, 1});
  // Backproject with the inverse intrinsics, translate by the baseline, project with the
  // intrinsics (monodepth2's BackprojectDepth and Project3D, written out for this transform).
  const torch::Tensor cam_x = depth * ((x - camera.cx) / camera.fx);
  const torch::Tensor cam_y = depth * ((y - camera.cy) / camera.fy);
  const torch::Tensor z = depth + 1e-7;
  const torch::Tensor u =
      (camera.fx * (cam_x + baseline.view({batch, 1, 1, 1})) + camera.cx * depth) / z;
  const torch::Tensor v = (camera.fy * cam_y + camera.cy * depth) / z;
  const torch::Tensor grid =
      torch::stack({(u / (width - 1) - 0.5) * 2, (v / (height - 1) - 0.5) * 2},
                   /*dim=*/-1)
          .squeeze(1);
  return F::grid_sample(source, grid,
                        F::GridSampleFuncOptions()
                            .mode(torch::kBilinear)
                            .padding_mode(torch::kBorder)
                            .align_corners(true));
}

torch::Tensor SsimTerm(const torch::Tensor& x_in, const torch::Tensor& y_in) {
  constexpr double kC1 = 0.01 * 0.01;
  constexpr double kC2 = 0.03 * 0.03;
  const torch::Tensor x = ReflectPad1(x_in);
  const torch::Tensor y = ReflectPad1(y_in);
  const torch::Tensor mu_x = BoxMean3x3(x);
  const torch::Tensor mu_y = BoxMean3x3(y);
  const torch::Tensor sigma_x = BoxMean3x3(x * x) - mu_x * mu_x;
  const torch::Tensor sigma_y = BoxMean3x3(y * y) - mu_y * mu_y;
  const torch::Tensor sigma_xy = BoxMean3x3(x * y) - mu_x * mu_y;
  const torch::Tensor numerator = (2 * mu_x * mu_y + kC1) * (2 * sigma_xy + kC2);
  const torch::Tensor denominator = (mu_x * mu_x + mu_y * mu_y + kC1) * (sigma_x + sigma_y + kC2);
  return torch::clamp((1 - numerator / denominator) / 2, 0, 1);
}

torch::Tensor ReprojectionLoss(const torch::Tensor& predicted, const torch::Tensor& target) {
  const torch::Tensor l1 = (target - predicted).abs().mean(1, /*keepdim=*/true);
  const torch::Tensor ssim = SsimTerm(predicted, target).mean(1, /*keepdim=*/true);
  return 0.85 * ssim + 0.15 * l1;
}

torch::Tensor SmoothnessLoss(const torch::Tensor& disparity, const torch::Tensor& image) {
  using torch::indexing::Slice;
  const torch::Tensor mean = disparity.mean({2, 3}, /*keepdim=*/true);
  const torch::Tensor d = disparity / (mean + 1e-7);
  auto dx = [](const torch::Tensor& t) {
    return (t.index({Slice(), Slice(), Slice(), Slice(0, -1)}) -
            t.index({Slice(), Slice(), Slice(), Slice(1, torch::indexing::None)}))
        .abs();
  };
  auto dy = [](const torch::Tensor& t) {
    return (t.index({Slice(), Slice(), Slice(0, -1), Slice()}) -
            t.index({Slice(), Slice(), Slice(1, torch::indexing::None), Slice()}))
        .abs();
  };
  const torch::Tensor weight_x = torch::exp(-dx(image).mean(1, /*keepdim=*/true));
  const torch::Tensor weight_y = torch::exp(-dy(image).mean(1, /*keepdim=*/true));
  return (dx(d) * weight_x).mean() + (dy(d) * weight_y).mean();
}

std::string HintMaskRuleName(HintMaskRule rule) {
  return rule == HintMaskRule::kOurs ? "ours" : "reference";
}

HintMaskRule ParseHintMaskRule(const std::string& name) {
  for (HintMaskRule rule : {HintMaskRule::kOurs, HintMaskRule::kReference}) {
    if (name == HintMaskRuleName(rule)) return rule;
  }
  throw std::invalid_argument("unknown hint mask '" + name + "' (expected ours or reference)");
}

LossMasks DepthHintsMasks(HintMaskRule rule, const torch::Tensor& predicted_reprojection,
                          const torch::Tensor& identity, const torch::Tensor& hint_reprojection,
                          const torch::Tensor& hint) {
  const auto type = predicted_reprojection.scalar_type();
  const torch::Tensor valid = hint > 0;
  LossMasks masks;
  if (rule == HintMaskRule::kOurs) {
    masks.reprojection = identity.defined() ? (predicted_reprojection <= identity).to(type)
                                            : torch::ones_like(predicted_reprojection);
    masks.hint = ((hint_reprojection < predicted_reprojection) & valid).to(type);
    return masks;
  }
  // trainer.py: depth_hint_reproj_loss += 1000 * (1 - depth_hint_mask), then argmin, which
  // takes the first of equal losses.
  const torch::Tensor penalised = hint_reprojection + 1000 * (~valid).to(type);
  std::vector<torch::Tensor> candidates = {predicted_reprojection};
  if (identity.defined()) candidates.push_back(identity);
  candidates.push_back(penalised);
  const torch::Tensor winner = torch::argmin(torch::cat(candidates, 1), 1, /*keepdim=*/true);
  const int64_t hint_index = static_cast<int64_t>(candidates.size()) - 1;
  masks.reprojection =
      identity.defined() ? (winner != 1).to(type) : torch::ones_like(predicted_reprojection);
  masks.hint = (winner == hint_index).to(type);
  return masks;
}

torch::Tensor HintTerm(const torch::Tensor& depth, const torch::Tensor& hint,
                       const torch::Tensor& mask) {
  return (torch::log1p((hint - depth).abs()) * mask).sum() / (mask.sum() + 1e-7);
}

std::string LossKindName(LossKind kind) {
  switch (kind) {
    case LossKind::kPhotometric:
      return "photometric";
    case LossKind::kDepthHints:
      return "depth-hints";
    case LossKind::kProxySupervised:
      return "l_ps";
    case LossKind::kSum:
      return "l_sum";
  }
  return "?";
}

LossKind ParseLossKind(const std::string& name) {
  for (LossKind kind : {LossKind::kPhotometric, LossKind::kDepthHints, LossKind::kProxySupervised,
                        LossKind::kSum}) {
    if (name == LossKindName(kind)) return kind;
  }
  throw std::invalid_argument("unknown loss '" + name +
                              "' (expected photometric, depth-hints, l_ps or l_sum)");
}

bool UsesHints(LossKind kind) { return kind != LossKind::kPhotometric; }

LossTerms ComputeLosses(const std::vector<torch::Tensor>& sigmoid_disparities,
                        const StereoBatch& batch, const HintCamera& camera,
                        const LossOptions& options) {
  const int height = static_cast<int>(batch.target.size(2));
  const int width = static_cast<int>(batch.target.size(3));
  const bool hints = UsesHints(options.kind);
  const bool reprojection_optimised = options.kind != LossKind::kProxySupervised;
  const torch::Tensor zero = torch::zeros({}, batch.target.options());

  torch::Tensor hint_valid, hint_reprojection, identity;
  if (hints) {
    hint_valid = (batch.hint > 0).to(batch.target.scalar_type());
    if (options.kind == LossKind::kDepthHints) {
      torch::NoGradGuard no_grad;
      // Holes get any positive depth to keep the warp finite; the masks exclude them.
      const torch::Tensor warp_depth = torch::where(batch.hint > 0, batch.hint, kMaxDepth);
      hint_reprojection = ReprojectionLoss(
          WarpFromOtherView(batch.source, warp_depth, batch.baseline, camera), batch.target);
    }
  }
  if (options.automask) {
    torch::NoGradGuard no_grad;
    identity =
        ReprojectionLoss(batch.source, batch.target) +
        torch::randn({batch.target.size(0), 1, height, width}, batch.target.options()) * 1e-5;
  }

  LossTerms terms;
  terms.total = zero, terms.reprojection = zero, terms.hint = zero, terms.smoothness = zero;
  for (size_t scale = 0; scale < sigmoid_disparities.size(); ++scale) {
    const torch::Tensor& sigmoid = sigmoid_disparities[scale];
    const torch::Tensor depth = DepthFromSigmoid(UpsampleTo(sigmoid, height, width));
    const torch::Tensor reprojection = ReprojectionLoss(
        WarpFromOtherView(batch.source, depth, batch.baseline, camera), batch.target);
    LossMasks masks;
    if (options.kind == LossKind::kDepthHints) {
      masks = DepthHintsMasks(options.mask, reprojection.detach(), identity, hint_reprojection,
                              batch.hint);
    } else {
      masks.reprojection = options.automask
                               ? (reprojection.detach() <= identity).to(reprojection.scalar_type())
                               : torch::ones_like(reprojection);
      masks.hint = hint_valid;
    }
    const torch::Tensor reprojection_term =
        (reprojection * masks.reprojection).sum() / (masks.reprojection.sum() + 1e-7);
    torch::Tensor total = reprojection_optimised ? reprojection_term : zero;
    terms.reprojection = terms.reprojection + reprojection_term.detach();

    if (hints) {
      const torch::Tensor hint_term = HintTerm(depth, batch.hint, masks.hint);
      total = total + hint_term;
      terms.hint = terms.hint + hint_term.detach();
      if (scale == 0) {
        terms.hint_used_pixels = masks.hint.sum();
        terms.hint_valid_pixels = hint_valid.sum();
        if (batch.thin.defined()) {
          terms.thin_hint_used_pixels = (masks.hint * batch.thin).sum();
          terms.thin_hint_valid_pixels = (hint_valid * batch.thin).sum();
        }
      }
    }
    if (options.smoothness > 0) {
      const torch::Tensor image = F::interpolate(
          batch.target, F::InterpolateFuncOptions()
                            .size(std::vector<int64_t>{sigmoid.size(2), sigmoid.size(3)})
                            .mode(torch::kArea));
      const torch::Tensor smoothness =
          SmoothnessLoss(sigmoid, image) * (options.smoothness / static_cast<double>(1 << scale));
      total = total + smoothness;
      terms.smoothness = terms.smoothness + smoothness.detach();
    }
    terms.total = terms.total + total;
  }
  const double scales = static_cast<double>(sigmoid_disparities.size());
  terms.total = terms.total / scales;
  terms.reprojection = terms.reprojection / scales;
  terms.hint = terms.hint / scales;
  terms.smoothness = terms.smoothness / scales;
  if (!hints) terms.hint_used_pixels = zero, terms.hint_valid_pixels = zero;
  if (!terms.thin_hint_used_pixels.defined()) {
    terms.thin_hint_used_pixels = zero, terms.thin_hint_valid_pixels = zero;
  }
  return terms;
}

}  // namespace depth_hints
