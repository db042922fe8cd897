#include "train/stereo_losses.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iterator>

#include "train/depth_network.h"

namespace depth_hints {
namespace {

constexpr double kC1 = 0.01 * 0.01, kC2 = 0.03 * 0.03;
// float32 variances E[x^2] - mu^2 of constant windows are off zero by ~1e-8, which moves the SSIM
// term by ~2e-5 against C2 = 9e-4.
constexpr double kFloat32Variance = 5e-5;

torch::Tensor Constant(float value, int channels = 3, int height = 3, int width = 3) {
  return torch::full({1, channels, height, width}, value);
}

// SSIM term of one pixel from its 3x3 windows, written out.
double SsimOfWindows(const double* x, const double* y) {
  double mx = 0, my = 0, xx = 0, yy = 0, xy = 0;
  for (int i = 0; i < 9; ++i) {
    mx += x[i] / 9, my += y[i] / 9, xx += x[i] * x[i] / 9, yy += y[i] * y[i] / 9;
    xy += x[i] * y[i] / 9;
  }
  const double sx = xx - mx * mx, sy = yy - my * my, sxy = xy - mx * my;
  const double ssim =
      ((2 * mx * my + kC1) * (2 * sxy + kC2)) / ((mx * mx + my * my + kC1) * (sx + sy + kC2));
  return std::clamp((1 - ssim) / 2, 0.0, 1.0);
}

TEST(StereoLosses, SsimOfConstantImagesIsTheClosedForm) {
  // Constant windows: no variance, SSIM = (2ab + C1) / (a^2 + b^2 + C1).
  const double a = 0.2, b = 0.6;
  const double expected = (1 - (2 * a * b + kC1) / (a * a + b * b + kC1)) / 2;  // 0.199950
  const torch::Tensor term = SsimTerm(Constant(a), Constant(b));
  EXPECT_NEAR(term.min().item<double>(), expected, kFloat32Variance);
  EXPECT_NEAR(term.max().item<double>(), expected, kFloat32Variance);
  EXPECT_NEAR(SsimTerm(Constant(a), Constant(a)).max().item<double>(), 0.0, 1e-7);
}

TEST(StereoLosses, SsimUsesReflectPaddedThreeByThreeWindows) {
  // 1 x 1 x 3 x 3 images; the centre pixel's window is the whole image, the corner's is the
  // reflect-101 padded neighbourhood (row -1 = row 1, column -1 = column 1).
  const float xv[9] = {0.1f, 0.5f, 0.9f, 0.3f, 0.7f, 0.2f, 0.8f, 0.4f, 0.6f};
  const float yv[9] = {0.2f, 0.4f, 0.8f, 0.3f, 0.9f, 0.1f, 0.7f, 0.5f, 0.5f};
  const torch::Tensor x = torch::from_blob(const_cast<float*>(xv), {1, 1, 3, 3}).clone();
  const torch::Tensor y = torch::from_blob(const_cast<float*>(yv), {1, 1, 3, 3}).clone();
  const torch::Tensor term = SsimTerm(x, y);
  double wx[9], wy[9];
  for (int i = 0; i < 9; ++i) wx[i] = xv[i], wy[i] = yv[i];
  EXPECT_NEAR(term[0][0][1][1].item<double>(), SsimOfWindows(wx, wy), 1e-5);
  const int reflect[3] = {1, 0, 1};  // rows/columns -1, 0, 1 of the corner's window
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      wx[r * 3 + c] = xv[reflect[r] * 3 + reflect[c]];
      wy[r * 3 + c] = yv[reflect[r] * 3 + reflect[c]];
    }
  }
  EXPECT_NEAR(term[0][0][0][0].item<double>(), SsimOfWindows(wx, wy), 1e-5);
}

TEST(StereoLosses, ReprojectionLossWeighsSsimAndL1) {
  const double a = 0.2, b = 0.6;
  const double ssim = (1 - (2 * a * b + kC1) / (a * a + b * b + kC1)) / 2;
  const torch::Tensor loss = ReprojectionLoss(Constant(a), Constant(b));
  ASSERT_EQ(loss.sizes(), (std::vector<int64_t>{1, 1, 3, 3}));
  EXPECT_NEAR(loss.max().item<double>(), 0.85 * ssim + 0.15 * 0.4, kFloat32Variance);  // 0.229958
}

TEST(StereoLosses, SmoothnessIsMeanNormalisedAndEdgeAware) {
  const torch::Tensor disparity = torch::tensor({1.f, 2.f, 3.f, 4.f}).view({1, 1, 2, 2});
  // Mean 2.5: |dx| = 1 / 2.5 in both rows, |dy| = 2 / 2.5 in both columns.
  EXPECT_NEAR(SmoothnessLoss(disparity, Constant(0.5f, 3, 2, 2)).item<double>(), 0.4 + 0.8, 1e-6);
  // An image edge of 0.5 between the columns (all channels) weighs dx by exp(-0.5).
  const torch::Tensor image =
      torch::tensor({0.f, 0.5f, 0.f, 0.5f}).view({1, 1, 2, 2}).expand({1, 3, 2, 2}).contiguous();
  EXPECT_NEAR(SmoothnessLoss(disparity, image).item<double>(), 0.4 * std::exp(-0.5) + 0.8, 1e-6);
}

TEST(StereoLosses, HintTermIsLogL1OverTheMask) {
  const torch::Tensor depth = torch::tensor({1.f, 2.f, 5.f, 3.f}).view({1, 1, 2, 2});
  const torch::Tensor hint = torch::tensor({2.f, 2.f, 1.f, 0.f}).view({1, 1, 2, 2});
  const torch::Tensor mask = torch::tensor({1.f, 1.f, 1.f, 0.f}).view({1, 1, 2, 2});
  const double expected = (std::log(2.0) + std::log(1.0) + std::log(5.0)) / 3;
  EXPECT_NEAR(HintTerm(depth, hint, mask).item<double>(), expected, 1e-6);
  EXPECT_NEAR(HintTerm(depth, hint, torch::zeros_like(mask)).item<double>(), 0.0, 1e-12);
}

TEST(StereoLosses, OurMaskIsExactlyLowerHintLossAndValidHint) {
  torch::manual_seed(7);
  const torch::Tensor hint_loss = torch::rand({2, 1, 16, 16});
  torch::Tensor predicted_loss = torch::rand({2, 1, 16, 16});
  predicted_loss.view(-1).slice(0, 0, 20).copy_(hint_loss.view(-1).slice(0, 0, 20));  // ties
  const torch::Tensor identity = torch::rand({2, 1, 16, 16});
  const torch::Tensor hint = torch::rand({2, 1, 16, 16}) * 10 * (torch::rand({2, 1, 16, 16}) > 0.3);
  const LossMasks masks =
      DepthHintsMasks(HintMaskRule::kOurs, predicted_loss, identity, hint_loss, hint);
  int64_t used = 0;
  for (int64_t i = 0; i < hint.numel(); ++i) {
    const float h = hint.view(-1)[i].item<float>();
    const float predicted = predicted_loss.view(-1)[i].item<float>();
    const bool expected = hint_loss.view(-1)[i].item<float>() < predicted && h > 0;
    ASSERT_EQ(masks.hint.view(-1)[i].item<float>(), expected ? 1.f : 0.f) << "pixel " << i;
    ASSERT_EQ(masks.reprojection.view(-1)[i].item<float>(),
              predicted <= identity.view(-1)[i].item<float>() ? 1.f : 0.f)
        << "pixel " << i;
    used += expected;
  }
  EXPECT_GT(used, 50);
  EXPECT_LT(used, hint.numel() - 50);
}

// One pixel per case: losses of the prediction, the identity and the hint, and the hint depth.
struct MaskCase {
  const char* what;
  float predicted, identity, hint_loss, hint;
  // Expected masks (reprojection, hint) under the reference's rule and under ours.
  float reference_reprojection, reference_hint, ours_reprojection, ours_hint;
};
constexpr MaskCase kMaskCases[] = {
    {"prediction wins", 0.1f, 0.3f, 0.2f, 5.f, 1, 0, 1, 0},
    {"identity wins, hint beats prediction", 0.3f, 0.1f, 0.2f, 5.f, 0, 0, 0, 1},
    {"hint wins, identity beats prediction", 0.3f, 0.2f, 0.1f, 5.f, 1, 1, 0, 1},
    {"hint wins, prediction beats identity", 0.2f, 0.3f, 0.1f, 5.f, 1, 1, 1, 1},
    {"invalid hint with the lowest loss, prediction next", 0.2f, 0.3f, 0.05f, 0.f, 1, 0, 1, 0},
    {"invalid hint with the lowest loss, identity next", 0.3f, 0.1f, 0.05f, 0.f, 0, 0, 0, 0},
    {"hint ties the prediction: the prediction is first", 0.2f, 0.3f, 0.2f, 5.f, 1, 0, 1, 0},
    {"hint ties the identity: the identity is first", 0.3f, 0.1f, 0.1f, 5.f, 0, 0, 0, 1},
    {"identity ties the prediction: the prediction is first", 0.2f, 0.2f, 0.3f, 5.f, 1, 0, 1, 0},
};

torch::Tensor MaskCaseColumn(float MaskCase::*field) {
  std::vector<float> values;
  for (const MaskCase& c : kMaskCases) values.push_back(c.*field);
  return torch::tensor(values).view({1, 1, 1, static_cast<int64_t>(values.size())});
}

TEST(StereoLosses, ReferenceMaskIsTheArgminOfPredictionIdentityAndHint) {
  const torch::Tensor predicted = MaskCaseColumn(&MaskCase::predicted);
  const torch::Tensor identity = MaskCaseColumn(&MaskCase::identity);
  const torch::Tensor hint_loss = MaskCaseColumn(&MaskCase::hint_loss);
  const torch::Tensor hint = MaskCaseColumn(&MaskCase::hint);
  const LossMasks reference =
      DepthHintsMasks(HintMaskRule::kReference, predicted, identity, hint_loss, hint);
  const LossMasks ours = DepthHintsMasks(HintMaskRule::kOurs, predicted, identity, hint_loss, hint);
  for (size_t i = 0; i < std::size(kMaskCases); ++i) {
    const MaskCase& c = kMaskCases[i];
    const int64_t x = static_cast<int64_t>(i);
    EXPECT_EQ(reference.reprojection[0][0][0][x].item<float>(), c.reference_reprojection) << c.what;
    EXPECT_EQ(reference.hint[0][0][0][x].item<float>(), c.reference_hint) << c.what;
    EXPECT_EQ(ours.reprojection[0][0][0][x].item<float>(), c.ours_reprojection) << c.what;
    EXPECT_EQ(ours.hint[0][0][0][x].item<float>(), c.ours_hint) << c.what;
  }
  // Without automasking the identity takes no part: reprojection everywhere, the hint where it
  // (valid) beats the prediction; both rules agree.
  const torch::Tensor no_identity;
  for (const HintMaskRule rule : {HintMaskRule::kReference, HintMaskRule::kOurs}) {
    const LossMasks masks = DepthHintsMasks(rule, predicted, no_identity, hint_loss, hint);
    for (size_t i = 0; i < std::size(kMaskCases); ++i) {
      const MaskCase& c = kMaskCases[i];
      const int64_t x = static_cast<int64_t>(i);
      EXPECT_EQ(masks.reprojection[0][0][0][x].item<float>(), 1.f) << c.what;
      EXPECT_EQ(masks.hint[0][0][0][x].item<float>(),
                c.hint > 0 && c.hint_loss < c.predicted ? 1.f : 0.f)
          << HintMaskRuleName(rule) << ": " << c.what;
    }
  }
  EXPECT_EQ(ParseHintMaskRule("reference"), HintMaskRule::kReference);
  EXPECT_THROW(ParseHintMaskRule("paper"), std::invalid_argument);
}

TEST(StereoLosses, DispToDepthMapsTheSigmoidToTheDepthRange) {
  const torch::Tensor depth = DepthFromSigmoid(torch::tensor({0.f, 1.f, 0.5f}));
  EXPECT_NEAR(depth[0].item<double>(), 100.0, 1e-3);
  EXPECT_NEAR(depth[1].item<double>(), 0.1, 1e-6);
  EXPECT_NEAR(depth[2].item<double>(), 1.0 / (0.01 + 9.99 * 0.5), 1e-6);
}

TEST(StereoLosses, LossKindsCombineTheTerms) {
  torch::manual_seed(3);
  const int h = 32, w = 64;
  StereoBatch batch;
  batch.target = torch::rand({2, 3, h, w});
  batch.source = torch::roll(batch.target, {3}, {3});
  batch.baseline = torch::tensor({-0.1f, 0.1f});
  batch.hint = torch::rand({2, 1, h, w}) * 30 * (torch::rand({2, 1, h, w}) > 0.2);
  std::vector<torch::Tensor> disparities;
  for (int s = 0; s < kNumScales; ++s) disparities.push_back(torch::rand({2, 1, h >> s, w >> s}));
  const HintCamera camera = HintCamera::Reference(w, h);
  LossOptions options;
  options.kind = LossKind::kPhotometric;
  const LossTerms photometric = ComputeLosses(disparities, batch, camera, options);
  EXPECT_NEAR(photometric.total.item<double>(), photometric.reprojection.item<double>(), 1e-6);
  EXPECT_EQ(photometric.hint.item<double>(), 0.0);

  options.kind = LossKind::kProxySupervised;
  const LossTerms ps = ComputeLosses(disparities, batch, camera, options);
  EXPECT_NEAR(ps.total.item<double>(), ps.hint.item<double>(), 1e-6);
  EXPECT_EQ(ps.hint_used_pixels.item<double>(), (batch.hint > 0).sum().item<double>());
  // l_ps at scale 0 alone is the hint term of the upsampled depth over every valid hint.
  const LossTerms ps0 = ComputeLosses({disparities[0]}, batch, camera, options);
  EXPECT_NEAR(
      ps0.total.item<double>(),
      HintTerm(DepthFromSigmoid(disparities[0]), batch.hint, (batch.hint > 0).to(torch::kFloat))
          .item<double>(),
      1e-6);

  options.kind = LossKind::kSum;
  const LossTerms sum = ComputeLosses(disparities, batch, camera, options);
  EXPECT_NEAR(sum.total.item<double>(), sum.reprojection.item<double>() + sum.hint.item<double>(),
              1e-6);
  EXPECT_NEAR(sum.hint.item<double>(), ps.hint.item<double>(), 1e-6);

  options.kind = LossKind::kDepthHints;
  const LossTerms hints = ComputeLosses(disparities, batch, camera, options);
  EXPECT_NEAR(hints.total.item<double>(),
              hints.reprojection.item<double>() + hints.hint.item<double>(), 1e-6);
  EXPECT_GT(hints.hint_used_pixels.item<double>(), 0);
  EXPECT_LT(hints.hint_used_pixels.item<double>(), ps.hint_used_pixels.item<double>());
  // The masks at scale 0 are DepthHintsMasks of the prediction's, the identity's (with the tie
  // noise drawn from torch's generator) and the hint's reprojection losses.
  const torch::Tensor depth0 = DepthFromSigmoid(disparities[0]);
  const torch::Tensor hint_warp_depth = torch::where(batch.hint > 0, batch.hint, 100.f);
  const torch::Tensor hint_loss = ReprojectionLoss(
      WarpFromOtherView(batch.source, hint_warp_depth, batch.baseline, camera), batch.target);
  const torch::Tensor predicted_loss = ReprojectionLoss(
      WarpFromOtherView(batch.source, depth0, batch.baseline, camera), batch.target);
  batch.thin = (torch::rand({2, 1, h, w}) > 0.8).to(torch::kFloat);
  for (const HintMaskRule rule : {HintMaskRule::kOurs, HintMaskRule::kReference}) {
    options.mask = rule;
    torch::manual_seed(11);
    const LossTerms one_scale = ComputeLosses({disparities[0]}, batch, camera, options);
    torch::manual_seed(11);
    const torch::Tensor identity =
        ReprojectionLoss(batch.source, batch.target) + torch::randn({2, 1, h, w}) * 1e-5;
    const LossMasks masks = DepthHintsMasks(rule, predicted_loss, identity, hint_loss, batch.hint);
    EXPECT_EQ(one_scale.hint_used_pixels.item<double>(), masks.hint.sum().item<double>());
    EXPECT_EQ(one_scale.thin_hint_used_pixels.item<double>(),
              (masks.hint * batch.thin).sum().item<double>());
    EXPECT_EQ(one_scale.thin_hint_valid_pixels.item<double>(),
              ((batch.hint > 0).to(torch::kFloat) * batch.thin).sum().item<double>());
    EXPECT_NEAR(
        one_scale.reprojection.item<double>(),
        ((predicted_loss * masks.reprojection).sum() / masks.reprojection.sum()).item<double>(),
        1e-6);
    EXPECT_NEAR(one_scale.hint.item<double>(),
                HintTerm(depth0, batch.hint, masks.hint).item<double>(), 1e-6);
  }
  EXPECT_THROW(ParseLossKind("l_sup"), std::invalid_argument);
  EXPECT_EQ(ParseLossKind("l_sum"), LossKind::kSum);
}

}  // namespace
}  // namespace depth_hints
