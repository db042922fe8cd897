#include "fusion/fusion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>

namespace depth_hints {
namespace {

// A plain transcription of the reference, one pixel at a time: warp every candidate, score
// 0.85 * SSIM term + 0.15 * L1 on 3x3 reflect-101 windows, take the first minimum (among the
// candidates that have a disparity for the never-win rule); a winning hole is no hint.
class PlainFusion {
 public:
  explicit PlainFusion(const FusionInputs& in) : in_(in) {}

  // loss[k] of every candidate at (x, y), in candidate order.
  std::vector<float> Losses(const std::vector<FusionCandidate>& candidates, int x, int y) const {
    std::vector<float> losses;
    for (const FusionCandidate& candidate : candidates) {
      losses.push_back(Loss(Warp(candidate.disparity), x, y));
    }
    return losses;
  }

  // The loss of the lookup image itself, unwarped, at (x, y).
  float UnwarpedLoss(int x, int y) const {
    const int w = in_.camera.width, h = in_.camera.height;
    std::vector<float> image(3 * w * h);
    for (int c = 0; c < 3; ++c) {
      for (int yy = 0; yy < h; ++yy) {
        for (int xx = 0; xx < w; ++xx) image[(c * h + yy) * w + xx] = Lookup(c, xx, yy);
      }
    }
    return Loss(image, x, y);
  }

  FusedHint Fuse(const std::vector<FusionCandidate>& candidates) const {
    const int w = in_.camera.width, h = in_.camera.height;
    std::vector<std::vector<float>> warped(candidates.size());
    for (size_t k = 0; k < candidates.size(); ++k) warped[k] = Warp(candidates[k].disparity);
    FusedHint hint{cv::Mat(h, w, CV_16SC1, cv::Scalar(0)),
                   cv::Mat(h, w, CV_8UC1, cv::Scalar(kHoleSetting)), 0.0};
    int filled = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        float best = std::numeric_limits<float>::infinity();
        int winner = -1;
        for (size_t k = 0; k < candidates.size(); ++k) {
          const bool hole = candidates[k].disparity.at<int16_t>(y, x) <= 0;
          if (hole && in_.options.holes.rule == HoleRule::kNeverWin) continue;
          const float loss = Loss(warped[k], x, y);
          if (loss < best) best = loss, winner = static_cast<int>(k);
        }
        if (winner < 0) continue;
        const int16_t raw = candidates[winner].disparity.at<int16_t>(y, x);
        if (raw <= 0) {  // a hole won: no hint, marked when its disparity was exactly 0
          if (raw == 0) hint.disparity.at<int16_t>(y, x) = kZeroDisparityHole;
          continue;
        }
        hint.disparity.at<int16_t>(y, x) = raw;
        hint.setting.at<uint8_t>(y, x) = candidates[winner].setting;
        ++filled;
      }
    }
    hint.coverage = static_cast<double>(filled) / (w * h);
    return hint;
  }

 private:
  float Base(int c, int x, int y) const {
    return static_cast<float>(in_.base_rgb.at<cv::Vec3b>(y, x)[c]) / 255.f;
  }
  float Lookup(int c, int x, int y) const {
    return static_cast<float>(in_.lookup_rgb.at<cv::Vec3b>(y, x)[c]) / 255.f;
  }

  // Warped image, channel-major: [c][y][x].
  std::vector<float> Warp(const cv::Mat& disparity) const {
    const int w = in_.camera.width, h = in_.camera.height;
    const auto& ik = in_.inverse_intrinsics;
    const HintCamera& cam = in_.camera;
    const float t = (in_.side == Side::kLeft ? -1.f : 1.f) * cam.baseline;
    const float P[3][4] = {
        {cam.fx, 0.f, cam.cx, cam.fx * t}, {0.f, cam.fy, cam.cy, 0.f}, {0.f, 0.f, 1.f, 0.f}};
    std::vector<float> out(3 * w * h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const float depth = cam.DepthFromRawDisparity(disparity.at<int16_t>(y, x));
        const float pix[3] = {static_cast<float>(x), static_cast<float>(y), 1.f};
        float point[4];
        for (int r = 0; r < 3; ++r) {
          point[r] =
              ((ik[3 * r] * pix[0] + ik[3 * r + 1] * pix[1]) + ik[3 * r + 2] * pix[2]) * depth;
        }
        point[3] = 1.f;
        float projected[3];
        for (int r = 0; r < 3; ++r) {
          projected[r] =
              ((P[r][0] * point[0] + P[r][1] * point[1]) + P[r][2] * point[2]) + P[r][3] * point[3];
        }
        const float u = projected[0] / (projected[2] + 1e-7f);
        const float v = projected[1] / (projected[2] + 1e-7f);
        const float gx = ((u / static_cast<float>(w - 1)) - 0.5f) * 2.f;
        const float gy = ((v / static_cast<float>(h - 1)) - 0.5f) * 2.f;
        float sx = (gx + 1.f) * (static_cast<float>(w - 1) / 2.f);
        float sy = (gy + 1.f) * (static_cast<float>(h - 1) / 2.f);
        sx = std::min(static_cast<float>(w - 1), std::max(sx, 0.f));
        sy = std::min(static_cast<float>(h - 1), std::max(sy, 0.f));
        const int x0 = static_cast<int>(std::floor(sx)), y0 = static_cast<int>(std::floor(sy));
        const float e = sx - static_cast<float>(x0), n = sy - static_cast<float>(y0);
        const float we = 1.f - e, s = 1.f - n;
        for (int c = 0; c < 3; ++c) {
          auto value = [&](int xx, int yy) { return xx < w && yy < h ? Lookup(c, xx, yy) : 0.f; };
          const float nw = value(x0, y0) * (s * we);
          const float ne = std::fma(value(x0 + 1, y0), s * e, nw);
          const float sw = std::fma(value(x0, y0 + 1), n * we, ne);
          out[(c * h + y) * w + x] = std::fma(value(x0 + 1, y0 + 1), n * e, sw);
        }
      }
    }
    return out;
  }

  static int Reflect(int i, int size) { return i < 0 ? -i : (i >= size ? 2 * size - 2 - i : i); }

  float Loss(const std::vector<float>& warped, int x, int y) const {
    const int w = in_.camera.width, h = in_.camera.height;
    float ssim_terms[3], l1_terms[3];
    for (int c = 0; c < 3; ++c) {
      float sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = Reflect(x + dx, w), yy = Reflect(y + dy, h);
          const float a = warped[(c * h + yy) * w + xx], b = Base(c, xx, yy);
          sx += a, sy += b, sxx += a * a, syy += b * b, sxy += a * b;
        }
      }
      const float mx = sx / 9.f, my = sy / 9.f;
      const float vx = sxx / 9.f - mx * mx, vy = syy / 9.f - my * my;
      const float cxy = sxy / 9.f - mx * my;
      const float c1 = static_cast<float>(0.01 * 0.01), c2 = static_cast<float>(0.03 * 0.03);
      const float num = ((2.f * mx) * my + c1) * (2.f * cxy + c2);
      const float den = ((mx * mx + my * my) + c1) * ((vx + vy) + c2);
      ssim_terms[c] = std::clamp((1.f - num / den) / 2.f, 0.f, 1.f);
      l1_terms[c] = std::fabs(Base(c, x, y) - warped[(c * h + y) * w + x]);
    }
    const float ssim = ((ssim_terms[0] + ssim_terms[1]) + ssim_terms[2]) / 3.f;
    const float l1 = ((l1_terms[0] + l1_terms[1]) + l1_terms[2]) / 3.f;
    return 0.85f * ssim + 0.15f * l1;
  }

  const FusionInputs& in_;
};

cv::Mat RandomImage(int w, int h, std::mt19937& rng) {
  cv::Mat image(h, w, CV_8UC3);
  std::uniform_int_distribution<int> value(0, 255);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) image.at<cv::Vec3b>(y, x)[c] = static_cast<uint8_t>(value(rng));
    }
  }
  cv::GaussianBlur(image, image, cv::Size(3, 3), 0.8);  // some spatial correlation
  return image;
}

// Candidates from a smooth random disparity field with per-candidate noise and holes.
std::vector<FusionCandidate> RandomCandidates(int w, int h, int count, std::mt19937& rng) {
  std::uniform_int_distribution<int> raw(16, 16 * 24), noise(-24, 24);
  std::bernoulli_distribution hole(0.15);
  std::vector<FusionCandidate> candidates;
  for (int k = 0; k < count; ++k) {
    cv::Mat disparity(h, w, CV_16SC1);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int value =
            hole(rng) ? (k % 2 ? -16 : 0) : std::max(1, raw(rng) / 8 + 3 * x + noise(rng));
        disparity.at<int16_t>(y, x) = static_cast<int16_t>(value);
      }
    }
    candidates.push_back({disparity, static_cast<uint8_t>(k + 2)});
  }
  return candidates;
}

FusionInputs MakeInputs(const cv::Mat& base, const cv::Mat& lookup, Side side,
                        HoleRule rule = HoleRule::kNeverWin) {
  FusionInputs inputs;
  inputs.options.holes.rule = rule;
  inputs.base_rgb = base;
  inputs.lookup_rgb = lookup;
  inputs.side = side;
  inputs.camera = HintCamera::Reference(base.cols, base.rows);
  inputs.inverse_intrinsics = inputs.camera.InverseIntrinsics();
  return inputs;
}

void ExpectSameHint(const FusedHint& a, const FusedHint& b) {
  ASSERT_EQ(cv::countNonZero(a.disparity != b.disparity), 0);
  ASSERT_EQ(cv::countNonZero(a.setting != b.setting), 0);
  EXPECT_EQ(a.coverage, b.coverage);
}

TEST(Fusion, EqualsPlainImplementationOnRandomImages) {
  std::mt19937 rng(7);
  for (Side side : {Side::kLeft, Side::kRight}) {
    for (const cv::Size size : {cv::Size(61, 23), cv::Size(128, 40)}) {
      const cv::Mat base = RandomImage(size.width, size.height, rng);
      const cv::Mat lookup = RandomImage(size.width, size.height, rng);
      const auto candidates = RandomCandidates(size.width, size.height, 6, rng);
      for (HoleRule rule : {HoleRule::kReference, HoleRule::kNeverWin}) {
        const FusionInputs inputs = MakeInputs(base, lookup, side, rule);
        ExpectSameHint(FuseCandidates(inputs, candidates), PlainFusion(inputs).Fuse(candidates));
      }
    }
  }
}

// Under the reference rule a hole competes with the colour of the lookup image's corner
// (row 0; column 0 seen from the left image, W-1 from the right): where the base image has that
// colour and the valid candidate warps to another one, the hole wins and the pixel has no hint.
TEST(Fusion, AHoleWinsWhereTheCornerColourFitsBetterUnderTheReferenceRule) {
  const int w = 40, h = 12;
  for (Side side : {Side::kLeft, Side::kRight}) {
    cv::Mat lookup(h, w, CV_8UC3, cv::Scalar(200, 200, 200));
    const int corner_x = side == Side::kLeft ? 0 : w - 1;
    lookup.at<cv::Vec3b>(0, corner_x) = cv::Vec3b(10, 20, 30);
    const cv::Mat base(h, w, CV_8UC3, cv::Scalar(10, 20, 30));
    cv::Mat valid(h, w, CV_16SC1, cv::Scalar(2 * kDisparityScale));
    cv::Mat holes(h, w, CV_16SC1, cv::Scalar(-16));
    const std::vector<FusionCandidate> candidates = {{valid, 0}, {holes, 1}};
    const FusedHint reference =
        FuseCandidates(MakeInputs(base, lookup, side, HoleRule::kReference), candidates);
    EXPECT_EQ(reference.coverage, 0.0);
    EXPECT_EQ(cv::countNonZero(reference.setting != kHoleSetting), 0);
    const FusedHint never_win =
        FuseCandidates(MakeInputs(base, lookup, side, HoleRule::kNeverWin), candidates);
    EXPECT_EQ(never_win.coverage, 1.0);
    EXPECT_EQ(cv::countNonZero(never_win.disparity != 2 * kDisparityScale), 0);
  }
}

TEST(Fusion, HolesNeverWinAndAllHolePixelsStayHoles) {
  std::mt19937 rng(3);
  const cv::Mat base = RandomImage(40, 12, rng), lookup = RandomImage(40, 12, rng);
  auto candidates = RandomCandidates(40, 12, 3, rng);
  for (auto& c : candidates) c.disparity.at<int16_t>(5, 7) = -16;  // no candidate here
  const FusedHint hint = FuseCandidates(MakeInputs(base, lookup, Side::kLeft), candidates);
  EXPECT_EQ(hint.disparity.at<int16_t>(5, 7), 0);
  EXPECT_EQ(hint.setting.at<uint8_t>(5, 7), kHoleSetting);
  for (int y = 0; y < 12; ++y) {
    for (int x = 0; x < 40; ++x) {
      const uint8_t setting = hint.setting.at<uint8_t>(y, x);
      if (setting == kHoleSetting) {
        for (auto& c : candidates) EXPECT_LE(c.disparity.at<int16_t>(y, x), 0);
        continue;
      }
      EXPECT_GT(hint.disparity.at<int16_t>(y, x), 0);
      EXPECT_EQ(candidates[setting - 2].disparity.at<int16_t>(y, x),
                hint.disparity.at<int16_t>(y, x));
    }
  }
}

TEST(Fusion, FirstCandidateWinsTies) {
  std::mt19937 rng(5);
  const cv::Mat base = RandomImage(32, 10, rng), lookup = RandomImage(32, 10, rng);
  auto candidates = RandomCandidates(32, 10, 1, rng);
  candidates.push_back({candidates[0].disparity.clone(), 9});
  const FusedHint hint = FuseCandidates(MakeInputs(base, lookup, Side::kLeft), candidates);
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 32; ++x) {
      if (candidates[0].disparity.at<int16_t>(y, x) > 0) {
        EXPECT_EQ(hint.setting.at<uint8_t>(y, x), candidates[0].setting);
      }
    }
  }
}

TEST(Fusion, PicksTheTrueDisparityOfAShiftedPair) {
  // The right image is the left shifted by 6 px: a left pixel at x is seen at x - 6.
  std::mt19937 rng(11);
  const int w = 96, h = 24, shift = 6;
  const cv::Mat wide = RandomImage(w + shift, h, rng);
  const cv::Mat left = wide(cv::Rect(0, 0, w, h)).clone();
  const cv::Mat right = wide(cv::Rect(shift, 0, w, h)).clone();
  std::vector<FusionCandidate> candidates;
  for (int d : {3, shift, 9}) {
    candidates.push_back(
        {cv::Mat(h, w, CV_16SC1, cv::Scalar(d * kDisparityScale)), static_cast<uint8_t>(d)});
  }
  const cv::Rect interior(12, 2, w - 24, h - 4);
  const FusedHint left_hint = FuseCandidates(MakeInputs(left, right, Side::kLeft), candidates);
  EXPECT_EQ(cv::countNonZero(left_hint.setting(interior) != shift), 0);
  EXPECT_EQ(left_hint.coverage, 1.0);
  // Seen from the right camera, a pixel at x is at x + 6 in the left image.
  const FusedHint right_hint = FuseCandidates(MakeInputs(right, left, Side::kRight), candidates);
  EXPECT_EQ(cv::countNonZero(right_hint.setting(interior) != shift), 0);
}

// The confidence signals against a brute force over all candidates' losses, for both rules:
// the winner's loss, the margin to the best candidate of another disparity (holes as one), the
// unwarped loss, the lowest loss of a hole candidate and the agreement within 1 px. The span
// skipping must leave them exact.
TEST(Fusion, ConfidenceSignalsEqualABruteForceOverTheCandidates) {
  std::mt19937 rng(17);
  const int w = 40, h = 14;
  const cv::Mat base = RandomImage(w, h, rng), lookup = RandomImage(w, h, rng);
  auto candidates = RandomCandidates(w, h, 5, rng);
  candidates[2].disparity = candidates[1].disparity.clone();  // a duplicate run, as 2x = 3x
  const cv::Rect left_half(0, 0, w / 2, h);
  candidates[3].disparity(left_half).copyTo(candidates[4].disparity(left_half));
  for (HoleRule rule : {HoleRule::kReference, HoleRule::kNeverWin}) {
    FusionInputs inputs = MakeInputs(base, lookup, Side::kLeft, rule);
    inputs.options.keep_confidence = true;
    inputs.options.keep_signals = true;
    const FusedHint hint = FuseCandidates(inputs, candidates);
    const PlainFusion plain(inputs);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int16_t d = hint.disparity.at<int16_t>(y, x);
        if (d <= 0) {
          EXPECT_EQ(hint.confidence.at<uint8_t>(y, x), 0);
          continue;
        }
        EXPECT_GE(hint.confidence.at<uint8_t>(y, x), 1);
        const std::vector<float> losses = plain.Losses(candidates, x, y);
        float best = std::numeric_limits<float>::infinity(), other = best, hole = best;
        int agreement = 0;
        for (size_t k = 0; k < candidates.size(); ++k) {
          const int16_t raw = candidates[k].disparity.at<int16_t>(y, x);
          agreement += raw > 0 && std::abs(raw - d) <= kDisparityScale;
          if (raw <= 0) hole = std::min(hole, losses[k]);
          if (rule == HoleRule::kNeverWin && raw <= 0) continue;
          if ((raw > 0 ? raw : 0) == d) {
            best = std::min(best, losses[k]);
          } else {
            other = std::min(other, losses[k]);
          }
        }
        ASSERT_EQ(hint.signals.loss.at<float>(y, x), best) << x << "," << y;
        ASSERT_EQ(hint.signals.margin.at<float>(y, x), other - best) << x << "," << y;
        ASSERT_EQ(hint.signals.agreement.at<uint8_t>(y, x), agreement);
        // The unwarped image: what a warp by 0 px gives (the lookup pixel itself).
        const float unwarped = plain.UnwarpedLoss(x, y);
        ASSERT_EQ(hint.signals.identity_margin.at<float>(y, x), unwarped - best);
        ASSERT_EQ(hint.signals.hole_margin.at<float>(y, x), hole - best);
        if (rule == HoleRule::kReference) {
          EXPECT_GE(hole - best, 0.f);
        }
        EXPECT_EQ(
            hint.confidence.at<uint8_t>(y, x),
            ConfidenceFromSignals(inputs.options.confidence_signal,
                                  {best, other - best, unwarped - best, hole - best, agreement},
                                  static_cast<int>(candidates.size())));
      }
    }
  }
}

// The confidence rule: the never-win hint, without the pixels below the minimum confidence.
TEST(Fusion, ConfidenceRuleDropsTheLeastConfidentPixelsOfTheNeverWinHint) {
  std::mt19937 rng(19);
  const cv::Mat base = RandomImage(48, 16, rng), lookup = RandomImage(48, 16, rng);
  const auto candidates = RandomCandidates(48, 16, 6, rng);
  FusionInputs never_win = MakeInputs(base, lookup, Side::kRight, HoleRule::kNeverWin);
  never_win.options.keep_confidence = true;
  const FusedHint all = FuseCandidates(never_win, candidates);
  FusionInputs confident = never_win;
  confident.options.holes = {HoleRule::kConfidence, 100};
  const FusedHint kept = FuseCandidates(confident, candidates);
  int dropped = 0;
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 48; ++x) {
      const bool keep = all.confidence.at<uint8_t>(y, x) >= 100;
      dropped += all.disparity.at<int16_t>(y, x) > 0 && !keep;
      EXPECT_EQ(kept.disparity.at<int16_t>(y, x), keep ? all.disparity.at<int16_t>(y, x) : 0);
      EXPECT_EQ(kept.setting.at<uint8_t>(y, x),
                keep ? all.setting.at<uint8_t>(y, x) : kHoleSetting);
    }
  }
  EXPECT_GT(dropped, 0);
  EXPECT_NEAR(kept.coverage, all.coverage - dropped / (48.0 * 16), 1e-12);
  // Without keep_confidence the hint carries none.
  confident.options.keep_confidence = false;
  EXPECT_TRUE(FuseCandidates(confident, candidates).confidence.empty());
}

TEST(Fusion, EveryConfidenceSignalRisesWithItsEvidence) {
  for (size_t k = 0; k < kConfidenceSignalCount; ++k) {
    const auto signal = static_cast<ConfidenceSignal>(k);
    const auto c = [&](float loss, float margin, float identity, int agreement) {
      return ConfidenceFromSignals(signal, {loss, margin, identity, identity, agreement}, 8);
    };
    const uint8_t low = c(0.3f, 0.f, -0.1f, 1), high = c(0.01f, 0.2f, 0.2f, 8);
    EXPECT_GE(low, 1) << NameOf(signal);
    EXPECT_GT(high, low) << NameOf(signal);
    EXPECT_EQ(ValueNamed<ConfidenceSignal>(NameOf(signal)), signal);
    EXPECT_FALSE(ConfidenceScale(signal).empty());
  }
  // The combined signals order by agreement first.
  EXPECT_GT(ConfidenceFromSignals(ConfidenceSignal::kCombined, {0.5f, 0, 0, 0, 3}, 8),
            ConfidenceFromSignals(ConfidenceSignal::kCombined, {0.05f, 0, 0, 0, 2}, 8));
  // combined-hole: a hint the reference rule keeps outranks one it drops at one agreement; two
  // more agreeing runs outrank that.
  EXPECT_GT(ConfidenceFromSignals(ConfidenceSignal::kCombinedHole, {0.1f, 0, 0, 0.01f, 3}, 8),
            ConfidenceFromSignals(ConfidenceSignal::kCombinedHole, {0.1f, 0, 0, -0.01f, 3}, 8));
  EXPECT_GT(ConfidenceFromSignals(ConfidenceSignal::kCombinedHole, {0.1f, 0, 0, -0.01f, 5}, 8),
            ConfidenceFromSignals(ConfidenceSignal::kCombinedHole, {0.1f, 0, 0, 0.01f, 3}, 8));
}

// The scale is 1 + std::lround(254 s), s clamped to [0, 1]: halves (agreement 2 of 5 runs gives
// s = 0.25, 63.5) round up, and a fine sweep of losses matches it everywhere.
TEST(Fusion, ConfidenceScaleRoundsAsLround) {
  const auto expected = [](double s) {
    return static_cast<int>(1 + std::lround(254 * std::clamp(s, 0.0, 1.0)));
  };
  for (int n = 1; n <= 12; ++n) {
    for (int a = 0; a <= n; ++a) {
      const double s = n > 1 ? (a - 1.0) / (n - 1.0) : 1.0;
      EXPECT_EQ(ConfidenceFromSignals(ConfidenceSignal::kAgreement, {0, 0, 0, 0, a}, n),
                expected(s))
          << a << " of " << n;
    }
  }
  EXPECT_EQ(ConfidenceFromSignals(ConfidenceSignal::kAgreement, {0, 0, 0, 0, 2}, 5), 65);  // 1 + 64
  for (int i = -10; i <= 200000; ++i) {
    const float loss = static_cast<float>(i) * 1e-5f;
    ASSERT_EQ(ConfidenceFromSignals(ConfidenceSignal::kLoss, {loss, 0, 0, 0, 0}, 8),
              expected(std::exp(-loss / 0.1)))
        << loss;
    ASSERT_EQ(ConfidenceFromSignals(ConfidenceSignal::kCombined, {loss, 0, 0, 0, 1 + i % 8}, 8),
              expected((i % 8 + std::exp(-loss / 0.1)) / 8))
        << loss;
  }
}

// The fusion's row pass (a float fast path, exact near rounding points) gives every pixel
// ConfidenceFromSignals' value: a million random pixels per signal, many within a few 1e-3 of a
// rounding point, with inf and NaN losses where there is no hint.
TEST(Fusion, RowConfidenceEqualsThePixelConfidenceEverywhere) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<float> loss(0.f, 1.2f), margin(-0.3f, 0.6f);
  std::bernoulli_distribution rare(0.02);
  constexpr size_t kPixels = 1 << 20;
  for (int candidates : {1, 3, 8, 12}) {
    std::uniform_int_distribution<int> agreement(1, candidates);
    RowLosses row;
    std::vector<uint8_t> has_hint(kPixels);
    for (size_t x = 0; x < kPixels; ++x) {
      const float best = rare(rng) ? 0.f : loss(rng);
      row.loss.push_back(best);
      row.other.push_back(rare(rng) ? std::numeric_limits<float>::infinity()
                                    : best + std::abs(margin(rng)));
      row.identity.push_back(best + margin(rng));
      row.hole.push_back(rare(rng) ? std::numeric_limits<float>::infinity() : best + margin(rng));
      row.agreement.push_back(static_cast<uint8_t>(agreement(rng)));
      has_hint[x] = !rare(rng);
      if (!has_hint[x] && rare(rng)) row.loss.back() = std::numeric_limits<float>::quiet_NaN();
    }
    for (size_t k = 0; k < kConfidenceSignalCount; ++k) {
      const auto signal = static_cast<ConfidenceSignal>(k);
      const std::vector<uint8_t> confidence = ConfidenceOfRow(signal, row, has_hint, candidates);
      size_t differing = 0;
      for (size_t x = 0; x < kPixels; ++x) {
        const float best = row.loss[x];
        const PixelSignals pixel{best, row.other[x] - best, row.identity[x] - best,
                                 row.hole[x] - best, row.agreement[x]};
        const int expected = has_hint[x] ? ConfidenceFromSignals(signal, pixel, candidates) : 0;
        differing += confidence[x] != expected;
      }
      EXPECT_EQ(differing, 0u) << NameOf(signal) << ", " << candidates << " candidates";
    }
  }
}

bool SameBits(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

// The whole fusion on the AVX2 + FMA kernels and on the baseline ones: the same hint,
// confidence and signals, bit for bit, for every hole rule and signal.
TEST(Fusion, BestKernelsGiveTheBaselineBits) {
  if (!UsesAvx2Kernels(KernelIsa::kBest)) {
    GTEST_SKIP() << "this CPU (or DEPTH_HINTS_KERNEL_ISA=baseline, or the build) gives no AVX2 + "
                    "FMA kernels, so there is no second copy to compare";
  }
  std::mt19937 rng(29);
  for (Side side : {Side::kLeft, Side::kRight}) {
    for (const cv::Size size : {cv::Size(3, 2), cv::Size(61, 23), cv::Size(250, 31)}) {
      const cv::Mat base = RandomImage(size.width, size.height, rng);
      const cv::Mat lookup = RandomImage(size.width, size.height, rng);
      auto candidates = RandomCandidates(size.width, size.height, 6, rng);
      candidates[3].disparity = candidates[2].disparity.clone();  // spans to skip
      for (HoleRule rule : {HoleRule::kReference, HoleRule::kNeverWin, HoleRule::kConfidence}) {
        for (ConfidenceSignal signal :
             {ConfidenceSignal::kCombined, ConfidenceSignal::kMargin,
              ConfidenceSignal::kIdentityMargin, ConfidenceSignal::kCombinedHole}) {
          FusionInputs inputs = MakeInputs(base, lookup, side, rule);
          inputs.options.keep_confidence = true;
          inputs.options.keep_signals = true;
          inputs.options.confidence_signal = signal;
          inputs.options.holes.min_confidence = 60;
          const FusedHint a = FuseCandidates(inputs, candidates);
          inputs.options.kernels = KernelIsa::kBaseline;
          const FusedHint b = FuseCandidates(inputs, candidates);
          SCOPED_TRACE(std::string(NameOf(rule)) + " " + NameOf(signal));
          EXPECT_TRUE(SameBits(a.disparity, b.disparity));
          EXPECT_TRUE(SameBits(a.setting, b.setting));
          EXPECT_TRUE(SameBits(a.confidence, b.confidence));
          EXPECT_TRUE(SameBits(a.signals.loss, b.signals.loss));
          EXPECT_TRUE(SameBits(a.signals.margin, b.signals.margin));
          EXPECT_TRUE(SameBits(a.signals.identity_margin, b.signals.identity_margin));
          EXPECT_TRUE(SameBits(a.signals.hole_margin, b.signals.hole_margin));
          EXPECT_TRUE(SameBits(a.signals.agreement, b.signals.agreement));
          EXPECT_GT(a.coverage, 0.0);
        }
      }
    }
  }
}

TEST(Fusion, RejectsMismatchedInputs) {
  std::mt19937 rng(1);
  const cv::Mat base = RandomImage(20, 10, rng);
  const cv::Mat lookup = RandomImage(21, 10, rng);
  EXPECT_THROW(FuseCandidates(MakeInputs(base, lookup, Side::kLeft), {}), std::invalid_argument);
}

}  // namespace
}  // namespace depth_hints
