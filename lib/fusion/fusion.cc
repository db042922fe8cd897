#include "fusion/fusion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

// Every operation below is one float32 operation of the reference, in its order; the build
// uses -ffp-contract=off, and std::fma stands where the reference's grid_sample fuses.

namespace depth_hints {
namespace {

const float kSsimC1 = static_cast<float>(0.01 * 0.01);
const float kSsimC2 = static_cast<float>(0.03 * 0.03);
const float kProjectionEps = 1e-7f;

// Three float planes of an image with a one-pixel reflect-101 border; Row(c, y) points at
// column 0 of row y, for y in [-1, height].
class PaddedPlanes {
 public:
  // Keeps the allocation when the size is unchanged.
  void Resize(int width, int height) {
    width_ = width;
    height_ = height;
    stride_ = width + 2;
    for (auto& plane : planes_) plane.resize(static_cast<size_t>(stride_) * (height + 2));
  }
  float* Row(int channel, int y) {
    return planes_[channel].data() + static_cast<size_t>(y + 1) * stride_ + 1;
  }
  const float* Row(int channel, int y) const {
    return planes_[channel].data() + static_cast<size_t>(y + 1) * stride_ + 1;
  }
  // Fills the border from the interior, mirroring about the edge pixel (ReflectionPad2d(1)).
  void ReflectBorder() {
    for (int c = 0; c < 3; ++c) {
      for (int y = 0; y < height_; ++y) {
        float* row = Row(c, y);
        row[-1] = row[width_ > 1 ? 1 : 0];
        row[width_] = row[width_ > 1 ? width_ - 2 : 0];
      }
      const int above = height_ > 1 ? 1 : 0;
      const int below = height_ > 1 ? height_ - 2 : 0;
      std::copy_n(Row(c, above) - 1, stride_, Row(c, -1) - 1);
      std::copy_n(Row(c, below) - 1, stride_, Row(c, height_) - 1);
    }
  }

 private:
  int width_ = 0, height_ = 0, stride_ = 2;
  std::array<std::vector<float>, 3> planes_;
};

// RGB uint8 -> three planes of value / 255 (ToTensor).
void ToUnitPlanes(const cv::Mat& rgb, PaddedPlanes* planes) {
  planes->Resize(rgb.cols, rgb.rows);
  for (int y = 0; y < rgb.rows; ++y) {
    const uint8_t* pixel = rgb.ptr<uint8_t>(y);
    for (int c = 0; c < 3; ++c) {
      float* row = planes->Row(c, y);
      for (int x = 0; x < rgb.cols; ++x) row[x] = static_cast<float>(pixel[3 * x + c]) / 255.f;
    }
  }
  planes->ReflectBorder();
}

// Mean of the 3x3 window at (x, y), summed in row-major order as AvgPool2d does.
inline float BoxMean(const float* above, const float* centre, const float* below, int x) {
  float sum = 0.f;
  sum += above[x - 1]; sum += above[x]; sum += above[x + 1];
  sum += centre[x - 1]; sum += centre[x]; sum += centre[x + 1];
  sum += below[x - 1]; sum += below[x]; sum += below[x + 1];
  return sum / 9.f;
}

inline float BoxMeanOfProducts(const float* a_above, const float* a_centre, const float* a_below,
                               const float* b_above, const float* b_centre, const float* b_below,
                               int x) {
  float sum = 0.f;
  sum += a_above[x - 1] * b_above[x - 1];
  sum += a_above[x] * b_above[x];
  sum += a_above[x + 1] * b_above[x + 1];
  sum += a_centre[x - 1] * b_centre[x - 1];
  sum += a_centre[x] * b_centre[x];
  sum += a_centre[x + 1] * b_centre[x + 1];
  sum += a_below[x - 1] * b_below[x - 1];
  sum += a_below[x] * b_below[x];
  sum += a_below[x + 1] * b_below[x + 1];
  return sum / 9.f;
}

// Per-pixel statistics of the base image that every candidate's SSIM reuses.
struct BaseStatistics {
  std::array<cv::Mat, 3> mean;      // mu_y
  std::array<cv::Mat, 3> variance;  // sigma_y = box(y*y) - mu_y^2
};

void ComputeBaseStatistics(const PaddedPlanes& base, int width, int height,
                           BaseStatistics* out) {
  BaseStatistics& stats = *out;
  for (int c = 0; c < 3; ++c) {
    stats.mean[c].create(height, width, CV_32F);
    stats.variance[c].create(height, width, CV_32F);
    for (int y = 0; y < height; ++y) {
      const float* above = base.Row(c, y - 1);
      const float* centre = base.Row(c, y);
      const float* below = base.Row(c, y + 1);
      float* mean = stats.mean[c].ptr<float>(y);
      float* variance = stats.variance[c].ptr<float>(y);
      for (int x = 0; x < width; ++x) {
        mean[x] = BoxMean(above, centre, below, x);
        variance[x] =
            BoxMeanOfProducts(above, centre, below, above, centre, below, x) - mean[x] * mean[x];
      }
    }
  }
}

// The camera ray [x, y, 1] -> invK [x, y, 1] of every pixel (BackprojectDepth before depth).
struct PixelRays {
  cv::Mat x, y, z;  // CV_32F each
  std::array<float, 9> inverse_intrinsics{};  // what they were computed for
};

// Recomputes only when the size or the intrinsics changed.
void UpdatePixelRays(const std::array<float, 9>& inv_k, int width, int height, PixelRays* out) {
  PixelRays& rays = *out;
  if (rays.x.cols == width && rays.x.rows == height && rays.inverse_intrinsics == inv_k) return;
  rays.inverse_intrinsics = inv_k;
  cv::Mat* outputs[3] = {&rays.x, &rays.y, &rays.z};
  for (int r = 0; r < 3; ++r) {
    const float a = inv_k[3 * r], b = inv_k[3 * r + 1], c = inv_k[3 * r + 2];
    outputs[r]->create(height, width, CV_32F);
    for (int y = 0; y < height; ++y) {
      float* out = outputs[r]->ptr<float>(y);
      const float fy = static_cast<float>(y);
      for (int x = 0; x < width; ++x) {
        out[x] = (a * static_cast<float>(x) + b * fy) + c * 1.f;
      }
    }
  }
}

// Row-major 3x4 P = (K T)[:3] for the stereo transform T = translation (t, 0, 0).
std::array<float, 12> ProjectionMatrix(const HintCamera& camera, Side side) {
  const float t = (side == Side::kLeft ? -1.f : 1.f) * camera.baseline;
  return {camera.fx, 0.f, camera.cx, camera.fx * t,  //
          0.f, camera.fy, camera.cy, 0.f,            //
          0.f, 0.f, 1.f, 0.f};
}

// Warps the lookup image into the base view with one candidate's disparity: the reference's
// backproject -> project -> normalise -> grid_sample(bilinear, border, align_corners=True).
class Warper {
 public:
  Warper(const FusionInputs& inputs, const PixelRays& rays, const PaddedPlanes& lookup)
      : camera_(inputs.camera),
        rays_(rays),
        projection_(ProjectionMatrix(inputs.camera, inputs.side)),
        lookup_(lookup) {}

  // `sample_x` and `sample_y` are scratch rows of width floats. With `previous_disparity`,
  // `warped` must hold the warp of that disparity: only pixels whose disparity differs are
  // warped again (the warp depends only on the pixel and its disparity).
  void Warp(const cv::Mat& disparity, const cv::Mat* previous_disparity,
            std::vector<float>& sample_x, std::vector<float>& sample_y,
            PaddedPlanes* warped) const {
    const int width = camera_.width, height = camera_.height;
    for (int y = 0; y < height; ++y) {
      const int16_t* raw = disparity.ptr<int16_t>(y);
      const int16_t* previous_raw =
          previous_disparity != nullptr ? previous_disparity->ptr<int16_t>(y) : nullptr;
      SampleCoordinatesRow(raw, rays_.x.ptr<float>(y), rays_.y.ptr<float>(y),
                           rays_.z.ptr<float>(y), sample_x.data(), sample_y.data());
      float* out[3] = {warped->Row(0, y), warped->Row(1, y), warped->Row(2, y)};
      for (int x = 0; x < width; ++x) {
        if (previous_raw != nullptr && previous_raw[x] == raw[x]) continue;
        const float sx = sample_x[x], sy = sample_y[x];
        const float x0 = std::floor(sx), y0 = std::floor(sy);
        const float east = sx - x0, west = 1.f - east;
        const float south = sy - y0, north = 1.f - south;
        const float w_nw = north * west, w_ne = north * east;
        const float w_sw = south * west, w_se = south * east;
        const int ix = static_cast<int>(x0), iy = static_cast<int>(y0);
        const bool has_east = ix + 1 < width, has_south = iy + 1 < height;
        for (int c = 0; c < 3; ++c) {
          const float* top = lookup_.Row(c, iy);
          const float* bottom = lookup_.Row(c, iy + 1);
          const float v_nw = top[ix];
          const float v_ne = has_east ? top[ix + 1] : 0.f;
          const float v_sw = has_south ? bottom[ix] : 0.f;
          const float v_se = has_east && has_south ? bottom[ix + 1] : 0.f;
          out[c][x] = std::fma(v_se, w_se, std::fma(v_sw, w_sw, std::fma(v_ne, w_ne, v_nw * w_nw)));
        }
      }
    }
    warped->ReflectBorder();
  }

 private:
  // Where each pixel of a row samples the lookup image, clamped to it (border padding).
  __attribute__((noinline)) void SampleCoordinatesRow(
      const int16_t* __restrict raw, const float* __restrict ray_x,
      const float* __restrict ray_y, const float* __restrict ray_z,
      float* __restrict sample_x, float* __restrict sample_y) const {
    const float width_m1 = static_cast<float>(camera_.width - 1);
    const float height_m1 = static_cast<float>(camera_.height - 1);
    const float x_scale = width_m1 / 2.f, y_scale = height_m1 / 2.f;
    const float depth_numerator = camera_.fx * camera_.baseline;
    const std::array<float, 12> p = projection_;
    const int width = camera_.width;
    for (int x = 0; x < width; ++x) {
      const float d = static_cast<float>(raw[x]) / static_cast<float>(kDisparityScale);
      const float depth = depth_numerator / (d + 1e-7f) * static_cast<float>(raw[x] > 0);
      const float cam_x = ray_x[x] * depth, cam_y = ray_y[x] * depth, cam_z = ray_z[x] * depth;
      const float px = ((p[0] * cam_x + p[1] * cam_y) + p[2] * cam_z) + p[3] * 1.f;
      const float py = ((p[4] * cam_x + p[5] * cam_y) + p[6] * cam_z) + p[7] * 1.f;
      const float pz = ((p[8] * cam_x + p[9] * cam_y) + p[10] * cam_z) + p[11] * 1.f;
      const float u = px / (pz + kProjectionEps);
      const float v = py / (pz + kProjectionEps);
      const float grid_x = ((u / width_m1) - 0.5f) * 2.f;
      const float grid_y = ((v / height_m1) - 0.5f) * 2.f;
      const float sx = (grid_x + 1.f) * x_scale, sy = (grid_y + 1.f) * y_scale;
      const float sx_low = sx > 0.f ? sx : 0.f, sy_low = sy > 0.f ? sy : 0.f;
      sample_x[x] = sx_low < width_m1 ? sx_low : width_m1;
      sample_y[x] = sy_low < height_m1 ? sy_low : height_m1;
    }
  }

  const HintCamera& camera_;
  const PixelRays& rays_;
  std::array<float, 12> projection_;
  const PaddedPlanes& lookup_;
};

// loss = 0.85 * mean_c clamp((1 - SSIM_c)/2, 0, 1) + 0.15 * mean_c |base_c - warped_c| for row y.
// One channel of a row: the SSIM term clamp((1 - SSIM)/2, 0, 1) and |y - x|, where x is the
// warped image (rows above, at and below y) and y the base image.
// Kept out of line so that the compiler vectorises it with the restrict guarantees intact.
__attribute__((noinline)) void SsimAndL1Row(const float* __restrict xa, const float* __restrict xc,
                  const float* __restrict xb, const float* __restrict ya,
                  const float* __restrict yc, const float* __restrict yb,
                  const float* __restrict mu_y, const float* __restrict sigma_y, int width,
                  float* __restrict ssim_out, float* __restrict l1_out) {
  for (int x = 0; x < width; ++x) {
    const float mu_x = BoxMean(xa, xc, xb, x);
    const float sigma_x = BoxMeanOfProducts(xa, xc, xb, xa, xc, xb, x) - mu_x * mu_x;
    const float sigma_xy = BoxMeanOfProducts(xa, xc, xb, ya, yc, yb, x) - mu_x * mu_y[x];
    const float numerator = ((2.f * mu_x) * mu_y[x] + kSsimC1) * (2.f * sigma_xy + kSsimC2);
    const float denominator =
        ((mu_x * mu_x + mu_y[x] * mu_y[x]) + kSsimC1) * ((sigma_x + sigma_y[x]) + kSsimC2);
    const float ssim = (1.f - numerator / denominator) / 2.f;
    ssim_out[x] = ssim < 0.f ? 0.f : (ssim > 1.f ? 1.f : ssim);
    l1_out[x] = std::fabs(yc[x] - xc[x]);
  }
}

// loss[x] for x in [begin, end) of row y; `ssim_term` and `l1_term` are scratch rows of
// 3 * width floats.
void PhotometricLossRow(const PaddedPlanes& warped, const PaddedPlanes& base,
                        const BaseStatistics& stats, int y, int begin, int end, int width,
                        std::vector<float>& ssim_term, std::vector<float>& l1_term,
                        float* __restrict loss) {
  const int count = end - begin;
  for (int c = 0; c < 3; ++c) {
    SsimAndL1Row(warped.Row(c, y - 1) + begin, warped.Row(c, y) + begin,
                 warped.Row(c, y + 1) + begin, base.Row(c, y - 1) + begin,
                 base.Row(c, y) + begin, base.Row(c, y + 1) + begin,
                 stats.mean[c].ptr<float>(y) + begin, stats.variance[c].ptr<float>(y) + begin,
                 count, ssim_term.data() + static_cast<size_t>(c) * width,
                 l1_term.data() + static_cast<size_t>(c) * width);
  }
  const float* __restrict s0 = ssim_term.data();
  const float* __restrict s1 = s0 + width;
  const float* __restrict s2 = s1 + width;
  const float* __restrict l0 = l1_term.data();
  const float* __restrict l1 = l0 + width;
  const float* __restrict l2 = l1 + width;
  for (int i = 0; i < count; ++i) {
    const float ssim = ((s0[i] + s1[i]) + s2[i]) / 3.f;
    const float l1_mean = ((l0[i] + l1[i]) + l2[i]) / 3.f;
    loss[begin + i] = 0.85f * ssim + 0.15f * l1_mean;
  }
}

using Span = std::pair<int, int>;  // [begin, end) of a row

// differs[x] |= a[x] != b[x]; out of line so that it vectorises (uint8_t may alias anything).
__attribute__((noinline)) void MarkDifferences(const int16_t* __restrict a,
                                               const int16_t* __restrict b, int width,
                                               uint8_t* __restrict differs) {
  for (int x = 0; x < width; ++x) differs[x] |= static_cast<uint8_t>(a[x] != b[x]);
}

// The spans of row y where a candidate's loss can differ from the previous candidate's: blocks
// of pixels whose 3x3 windows (reflect-101) hold a different disparity somewhere. Elsewhere the
// two losses are equal (the warp depends only on the pixel and its disparity), so the later
// candidate cannot win there and its loss need not be computed.
void SpansThatDiffer(const cv::Mat& disparity, const cv::Mat& previous, int y,
                     std::vector<uint8_t>& column_differs, std::vector<Span>* spans) {
  constexpr int kBlock = 16;
  const int width = disparity.cols;
  const int first_row = std::max(y - 1, 0), last_row = std::min(y + 1, disparity.rows - 1);
  std::fill(column_differs.begin(), column_differs.end(), 0);
  for (int r = first_row; r <= last_row; ++r) {
    MarkDifferences(disparity.ptr<int16_t>(r), previous.ptr<int16_t>(r), width,
                    column_differs.data());
  }
  spans->clear();
  for (int begin = 0; begin < width; begin += kBlock) {
    const int end = std::min(begin + kBlock, width);
    const auto window_begin = column_differs.begin() + std::max(begin - 1, 0);
    const auto window_end = column_differs.begin() + std::min(end + 1, width);
    if (std::find(window_begin, window_end, 1) == window_end) continue;
    if (!spans->empty() && spans->back().second == begin) {
      spans->back().second = end;
    } else {
      spans->push_back({begin, end});
    }
  }
}

// The winner's disparity before any candidate was scored.
constexpr int16_t kNoWinner = std::numeric_limits<int16_t>::min();

// For the confidence: keeps `other` = the lowest loss of a candidate whose disparity differs
// from the current winner's (`winner`, holes counted as one disparity, 0), run before `best`
// takes the new losses. Skipped pixels (SpansThatDiffer) repeat an earlier (disparity, loss)
// pair, which leaves this minimum unchanged, so the skip stays exact here too.
void TrackRunnerUp(const int16_t* raw, const float* loss, const float* best, int begin, int end,
                   bool holes_compete, int16_t* winner, float* other) {
  for (int x = begin; x < end; ++x) {
    if (!holes_compete && raw[x] <= 0) continue;  // holes are no candidates under never-win
    const int16_t d = raw[x] > 0 ? raw[x] : 0;
    if (loss[x] < best[x]) {
      if (d != winner[x]) other[x] = best[x];  // +inf before the first winner
      winner[x] = d;
    } else if (d != winner[x] && loss[x] < other[x]) {
      other[x] = loss[x];
    }
  }
}

}  // namespace

const char* HoleRuleName(HoleRule rule) {
  switch (rule) {
    case HoleRule::kReference:
      return "reference";
    case HoleRule::kNeverWin:
      return "never-win";
    case HoleRule::kConfidence:
      return "confidence";
  }
  return "";
}

std::optional<HoleRule> ParseHoleRule(const std::string& name) {
  for (HoleRule rule : {HoleRule::kReference, HoleRule::kNeverWin, HoleRule::kConfidence}) {
    if (name == HoleRuleName(rule)) return rule;
  }
  return std::nullopt;
}

const char* ConfidenceSignalName(ConfidenceSignal signal) {
  switch (signal) {
    case ConfidenceSignal::kLoss:
      return "loss";
    case ConfidenceSignal::kMargin:
      return "margin";
    case ConfidenceSignal::kIdentityMargin:
      return "identity-margin";
    case ConfidenceSignal::kAgreement:
      return "agreement";
    case ConfidenceSignal::kCombined:
      return "combined";
  }
  return "";
}

std::optional<ConfidenceSignal> ParseConfidenceSignal(const std::string& name) {
  for (ConfidenceSignal signal :
       {ConfidenceSignal::kLoss, ConfidenceSignal::kMargin, ConfidenceSignal::kIdentityMargin,
        ConfidenceSignal::kAgreement, ConfidenceSignal::kCombined}) {
    if (name == ConfidenceSignalName(signal)) return signal;
  }
  return std::nullopt;
}

namespace {

// value in [0, 1] -> 1..255.
uint8_t Quantise(double value) {
  return static_cast<uint8_t>(1 + std::lround(254 * std::clamp(value, 0.0, 1.0)));
}

// The monotone maps of each signal to [0, 1] (higher = more likely right); their scales put
// the signals' typical ranges on KITTI-like images (losses 0..0.3, margins 0..0.1) across it.
double LossScore(float loss) { return std::exp(-loss / 0.1); }
double MarginScore(float margin) { return 1.0 - std::exp(-margin / 0.02); }
double IdentityMarginScore(float margin) { return 1.0 / (1.0 + std::exp(-margin / 0.03)); }
double AgreementScore(int agreement, int candidates) {
  return candidates > 1 ? (agreement - 1.0) / (candidates - 1.0) : 1.0;
}

}  // namespace

uint8_t ConfidenceFromSignals(ConfidenceSignal signal, float loss, float margin,
                              float identity_margin, int agreement, int candidates) {
  switch (signal) {
    case ConfidenceSignal::kLoss:
      return Quantise(LossScore(loss));
    case ConfidenceSignal::kMargin:
      return Quantise(MarginScore(margin));
    case ConfidenceSignal::kIdentityMargin:
      return Quantise(IdentityMarginScore(identity_margin));
    case ConfidenceSignal::kAgreement:
      return Quantise(AgreementScore(agreement, candidates));
    case ConfidenceSignal::kCombined:  // the agreement first, the loss within each agreement
      return Quantise((agreement - 1 + LossScore(loss)) / std::max(candidates, 1));
  }
  return 1;
}

std::string ConfidenceScale(ConfidenceSignal signal) {
  const std::string common =
      "0 = no hint; 1..255 = 1 + round(254 * s), higher = more likely right, where s = ";
  switch (signal) {
    case ConfidenceSignal::kLoss:
      return common + "exp(-loss / 0.1) of the winner's reprojection loss";
    case ConfidenceSignal::kMargin:
      return common +
             "1 - exp(-m / 0.02), m = lowest loss of another disparity minus the winner's";
    case ConfidenceSignal::kIdentityMargin:
      return common + "1 / (1 + exp(-m / 0.03)), m = unwarped loss minus the winner's";
    case ConfidenceSignal::kAgreement:
      return common + "(a - 1) / (n - 1), a of the n sweep runs within 1 px of the winner";
    case ConfidenceSignal::kCombined:
      return common +
             "(a - 1 + exp(-loss / 0.1)) / n: a of the n sweep runs within 1 px of the winner, "
             "loss the winner's reprojection loss";
  }
  return common;
}

namespace {

// The confidence (and, if asked, the signals) of every pixel with a hint; 0 elsewhere.
void ComputeConfidence(const FusionInputs& inputs, const std::vector<FusionCandidate>& candidates,
                       const cv::Mat& best_loss, const cv::Mat& other_loss,
                       const cv::Mat& identity_loss, FusedHint* hint) {
  const int width = inputs.camera.width, height = inputs.camera.height;
  const int count = static_cast<int>(candidates.size());
  const bool keep_signals = inputs.options.keep_signals;
  hint->confidence.create(height, width, CV_8UC1);
  ConfidenceSignals& signals = hint->signals;
  if (keep_signals) {
    signals.loss = cv::Mat::zeros(height, width, CV_32F);
    signals.margin = cv::Mat::zeros(height, width, CV_32F);
    signals.identity_margin = cv::Mat::zeros(height, width, CV_32F);
    signals.agreement = cv::Mat::zeros(height, width, CV_8U);
  }
  std::vector<const int16_t*> rows(candidates.size());
  for (int y = 0; y < height; ++y) {
    for (int k = 0; k < count; ++k) rows[k] = candidates[k].disparity.ptr<int16_t>(y);
    const int16_t* disparity = hint->disparity.ptr<int16_t>(y);
    const float* best = best_loss.ptr<float>(y);
    const float* other = other_loss.ptr<float>(y);
    const float* identity = identity_loss.ptr<float>(y);
    uint8_t* confidence = hint->confidence.ptr<uint8_t>(y);
    for (int x = 0; x < width; ++x) {
      const int16_t d = disparity[x];
      if (d <= 0) {
        confidence[x] = 0;
        continue;
      }
      int agreement = 0;
      for (int k = 0; k < count; ++k) {
        const int16_t value = rows[k][x];
        agreement += value > 0 && std::abs(value - d) <= kDisparityScale;
      }
      const float margin = other[x] - best[x];
      const float identity_margin = identity[x] - best[x];
      confidence[x] = ConfidenceFromSignals(inputs.options.confidence_signal, best[x], margin,
                                            identity_margin, agreement, count);
      if (keep_signals) {
        signals.loss.ptr<float>(y)[x] = best[x];
        signals.margin.ptr<float>(y)[x] = margin;
        signals.identity_margin.ptr<float>(y)[x] = identity_margin;
        signals.agreement.ptr<uint8_t>(y)[x] = static_cast<uint8_t>(agreement);
      }
    }
  }
}

}  // namespace

struct FusionWorkspace::Buffers {
  PaddedPlanes base, lookup, warped;
  BaseStatistics stats;
  PixelRays rays;
  cv::Mat best_loss, best_index;
  cv::Mat other_loss, winner_raw;  // for the confidence: see TrackRunnerUp
  cv::Mat identity_loss;
  std::vector<float> loss, ssim_term, l1_term, sample_x, sample_y;
  std::vector<uint8_t> column_differs;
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

  FusionWorkspace::Buffers& b = *workspace->buffers_;
  const PaddedPlanes& base = b.base;
  ToUnitPlanes(inputs.base_rgb, &b.base);
  ToUnitPlanes(inputs.lookup_rgb, &b.lookup);
  ComputeBaseStatistics(base, width, height, &b.stats);
  const BaseStatistics& stats = b.stats;
  UpdatePixelRays(inputs.inverse_intrinsics, width, height, &b.rays);
  const Warper warper(inputs, b.rays, b.lookup);

  cv::Mat& best_loss = b.best_loss;
  cv::Mat& best_index = b.best_index;
  best_loss.create(height, width, CV_32F);
  best_loss.setTo(std::numeric_limits<float>::infinity());
  best_index.create(height, width, CV_8U);
  best_index.setTo(kHoleSetting);
  PaddedPlanes& warped = b.warped;
  warped.Resize(width, height);
  std::vector<float>&loss = b.loss, &ssim_term = b.ssim_term, &l1_term = b.l1_term,
                     &sample_x = b.sample_x, &sample_y = b.sample_y;
  loss.resize(width);
  ssim_term.resize(3 * static_cast<size_t>(width));
  l1_term.resize(ssim_term.size());
  sample_x.resize(width);
  sample_y.resize(width);
  b.column_differs.resize(width);
  std::vector<Span>& spans = b.spans;
  const bool with_confidence = inputs.options.keep_confidence || inputs.options.keep_signals ||
                               inputs.options.hole_rule == HoleRule::kConfidence;
  if (with_confidence) {
    b.other_loss.create(height, width, CV_32F);
    b.other_loss.setTo(std::numeric_limits<float>::infinity());
    b.winner_raw.create(height, width, CV_16S);
    b.winner_raw.setTo(kNoWinner);
    // The identity loss: the other image unwarped, against the base image.
    b.identity_loss.create(height, width, CV_32F);
    for (int y = 0; y < height; ++y) {
      PhotometricLossRow(b.lookup, base, stats, y, 0, width, width, ssim_term, l1_term,
                         b.identity_loss.ptr<float>(y));
    }
  }
  // With holes competing too, the skip of SpansThatDiffer stays exact: a later candidate whose
  // 3x3 window of disparities equals its predecessor's has the same loss and loses the tie.
  const bool holes_compete = inputs.options.hole_rule == HoleRule::kReference;
  for (size_t k = 0; k < candidates.size(); ++k) {
    const cv::Mat& disparity = candidates[k].disparity;
    const cv::Mat* previous = k > 0 ? &candidates[k - 1].disparity : nullptr;
    warper.Warp(disparity, previous, sample_x, sample_y, &warped);
    for (int y = 0; y < height; ++y) {
      if (previous != nullptr) {
        SpansThatDiffer(disparity, *previous, y, b.column_differs, &spans);
      } else {
        spans.assign(1, {0, width});
      }
      const int16_t* raw = disparity.ptr<int16_t>(y);
      float* best = best_loss.ptr<float>(y);
      uint8_t* index = best_index.ptr<uint8_t>(y);
      float* other = with_confidence ? b.other_loss.ptr<float>(y) : nullptr;
      int16_t* winner = with_confidence ? b.winner_raw.ptr<int16_t>(y) : nullptr;
      for (const auto& [begin, end] : spans) {
        PhotometricLossRow(warped, base, stats, y, begin, end, width, ssim_term, l1_term,
                           loss.data());
        if (other != nullptr) {
          TrackRunnerUp(raw, loss.data(), best, begin, end, holes_compete, winner, other);
        }
        for (int x = begin; x < end; ++x) {
          const bool wins = (holes_compete || raw[x] > 0) && loss[x] < best[x];
          best[x] = wins ? loss[x] : best[x];
          index[x] = wins ? static_cast<uint8_t>(k) : index[x];
        }
      }
    }
  }

  FusedHint hint;
  hint.disparity.create(height, width, CV_16SC1);
  hint.setting.create(height, width, CV_8UC1);
  size_t filled = 0;
  for (int y = 0; y < height; ++y) {
    const uint8_t* index = best_index.ptr<uint8_t>(y);
    int16_t* disparity = hint.disparity.ptr<int16_t>(y);
    uint8_t* setting = hint.setting.ptr<uint8_t>(y);
    for (int x = 0; x < width; ++x) {
      // A winning hole (reference rule) is no hint, as is a pixel no candidate won.
      if (index[x] == kHoleSetting || candidates[index[x]].disparity.ptr<int16_t>(y)[x] <= 0) {
        disparity[x] = 0;
        setting[x] = kHoleSetting;
      } else {
        disparity[x] = candidates[index[x]].disparity.ptr<int16_t>(y)[x];
        setting[x] = candidates[index[x]].setting;
        ++filled;
      }
    }
  }
  if (with_confidence) {
    ComputeConfidence(inputs, candidates, best_loss, b.other_loss, b.identity_loss, &hint);
    if (inputs.options.hole_rule == HoleRule::kConfidence) {
      for (int y = 0; y < height; ++y) {
        uint8_t* confidence = hint.confidence.ptr<uint8_t>(y);
        int16_t* disparity = hint.disparity.ptr<int16_t>(y);
        uint8_t* setting = hint.setting.ptr<uint8_t>(y);
        for (int x = 0; x < width; ++x) {
          if (disparity[x] <= 0 || confidence[x] >= inputs.options.min_confidence) continue;
          disparity[x] = 0;
          setting[x] = kHoleSetting;
          confidence[x] = 0;
          --filled;
        }
      }
    }
    if (!inputs.options.keep_confidence) hint.confidence.release();
  }
  hint.coverage = static_cast<double>(filled) / (static_cast<double>(width) * height);
  return hint;
}

}  // namespace depth_hints
