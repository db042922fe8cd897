// Speed of the fusion (warp, DSSIM + L1, argmin) per image side at the reference's hint size,
// on one thread (not a test; built in Release):
//  - BM_FuseCandidates: random images and noisy candidates (no span is skipped), with as many
//    candidates as the reference's sweep has distinct runs (8) and fewer;
//  - BM_FuseSweep: the native sweep's 8 runs of the first shared KITTI pair, per kernel copy
//    and per confidence choice (skipped without ../shared);
//  - BM_ConfidenceOverhead: the same, what a confidence adds, timed alternately with and
//    without it (the counter overhead_percent).
// Run: build/tests/fusion_benchmarks [--benchmark_filter=...].
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "fusion/fusion.h"
#include "image/image_io.h"
#include "image/pillow_resize.h"
#include "stereo/sgbm_sweep.h"

namespace depth_hints {
namespace {

cv::Mat TexturedImage(cv::Size size, cv::RNG& rng) {
  cv::Mat rgb(size, CV_8UC3);
  rng.fill(rgb, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(rgb, rgb, cv::Size(5, 5), 1.5);
  return rgb;
}

// Disparities like SGBM's: a ramp of 1 to ~60 px across the image, noise of +-1.5 px, and
// 10 % holes (negative, as SGBM marks them).
std::vector<FusionCandidate> Candidates(cv::Size size, int count) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> noise(-24, 24);
  std::bernoulli_distribution hole(0.10);
  std::vector<FusionCandidate> candidates;
  for (int k = 0; k < count; ++k) {
    cv::Mat disparity(size, CV_16SC1);
    for (int y = 0; y < size.height; ++y) {
      for (int x = 0; x < size.width; ++x) {
        const int ramp = 16 + 16 * 60 * x / size.width;
        disparity.at<int16_t>(y, x) =
            static_cast<int16_t>(hole(rng) ? -16 : std::max(1, ramp + noise(rng)));
      }
    }
    candidates.push_back({disparity, static_cast<uint8_t>(k)});
  }
  return candidates;
}

void BM_FuseCandidates(benchmark::State& state) {
  const cv::Size size(1024, 320);
  cv::RNG rng(3);
  FusionInputs inputs;
  inputs.base_rgb = TexturedImage(size, rng);
  inputs.lookup_rgb = TexturedImage(size, rng);
  inputs.side = Side::kLeft;
  inputs.camera = HintCamera::Reference(size.width, size.height);
  inputs.inverse_intrinsics = inputs.camera.InverseIntrinsics();
  const auto candidates = Candidates(size, static_cast<int>(state.range(0)));
  FusionWorkspace workspace;
  for (auto _ : state) {
    FusedHint hint = FuseCandidates(inputs, candidates, &workspace);
    benchmark::DoNotOptimize(hint.disparity.data);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FuseCandidates)
    ->ArgName("candidates")
    ->Arg(8)
    ->Arg(4)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

// The fusion inputs and candidates of a real sweep: left view of the first shared KITTI pair.
struct SweepCase {
  SweepCase() {
    const std::filesystem::path dir = std::filesystem::path(DEPTH_HINTS_SHARED_DIR) /
                                      "data/kitti_raw/2011_09_26/2011_09_26_drive_0001_sync";
    const std::filesystem::path left = dir / "image_02/data/0000000025.png";
    const std::filesystem::path right = dir / "image_03/data/0000000025.png";
    const cv::Size size(1024, 320);
    if (!std::filesystem::exists(left) || !std::filesystem::exists(right)) return;
    const std::pair<cv::Mat, cv::Mat> pair = {
        PillowLanczosResize(ReadRgbImage(left.string()), size),
        PillowLanczosResize(ReadRgbImage(right.string()), size)};
    inputs.base_rgb = pair.first;
    inputs.lookup_rgb = pair.second;
    inputs.side = Side::kLeft;
    inputs.camera = HintCamera::Reference(size.width, size.height);
    inputs.inverse_intrinsics = inputs.camera.WarpInverseIntrinsics();
    const SweepMatcher matcher(SweepConfig::Reference(), MatcherKind::kNative);
    const std::vector<cv::Mat> runs = matcher.MatchAll(pair.first, pair.second, Side::kLeft);
    for (size_t run = 0; run < runs.size(); ++run) {
      candidates.push_back({runs[run], static_cast<uint8_t>(matcher.plan().setting_of_run[run])});
    }
  }
  FusionInputs inputs;
  std::vector<FusionCandidate> candidates;
};

enum class Extra { kNone, kConfidence, kSignals };

// The first shared KITTI pair's sweep with these choices; nullptr (and the benchmark skipped)
// without ../shared.
const SweepCase& Sweep() {
  static const SweepCase sweep;
  return sweep;
}

const FusionInputs* SweepInputs(benchmark::State& state, KernelIsa kernels, HoleRule rule,
                                Extra extra, FusionInputs* inputs) {
  const SweepCase& sweep = Sweep();
  if (sweep.candidates.empty()) {
    state.SkipWithError("needs the first shared KITTI pair under ../shared/data/kitti_raw");
    return nullptr;
  }
  *inputs = sweep.inputs;
  inputs->options.kernels = kernels;
  inputs->options.holes = {rule, kDefaultMinConfidence};
  inputs->options.keep_confidence = extra != Extra::kNone;
  inputs->options.keep_signals = extra == Extra::kSignals;
  return inputs;
}

const std::vector<FusionCandidate>& SweepCandidates() { return Sweep().candidates; }

void BM_FuseSweep(benchmark::State& state, KernelIsa kernels, HoleRule rule, Extra extra) {
  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  cv::setNumThreads(1);
  FusionInputs inputs;
  if (SweepInputs(state, kernels, rule, extra, &inputs) == nullptr) return;
  FusionWorkspace workspace;
  for (auto _ : state) {
    FusedHint hint = FuseCandidates(inputs, SweepCandidates(), &workspace);
    benchmark::DoNotOptimize(hint.disparity.data);
  }
  state.SetItemsProcessed(state.iterations());
}

// What a confidence adds to the reference rule's fusion, on a noisy machine: every iteration
// fuses once without and once with it, alternating, and the counter overhead_percent is
// 100 (sum with / sum without - 1) over all of them.
void BM_ConfidenceOverhead(benchmark::State& state, KernelIsa kernels, HoleRule rule, Extra extra) {
  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  cv::setNumThreads(1);
  FusionInputs plain, with;
  if (SweepInputs(state, kernels, HoleRule::kReference, Extra::kNone, &plain) == nullptr ||
      SweepInputs(state, kernels, rule, extra, &with) == nullptr) {
    return;
  }
  FusionWorkspace workspace;
  double plain_seconds = 0, with_seconds = 0;
  const auto time = [&](const FusionInputs& inputs) {
    const auto start = std::chrono::steady_clock::now();
    FusedHint hint = FuseCandidates(inputs, SweepCandidates(), &workspace);
    benchmark::DoNotOptimize(hint.disparity.data);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  for (auto _ : state) {
    plain_seconds += time(plain);
    with_seconds += time(with);
  }
  state.counters["overhead_percent"] = 100 * (with_seconds / plain_seconds - 1);
  state.counters["without_ms"] = 1e3 * plain_seconds / state.iterations();
}
BENCHMARK_CAPTURE(BM_ConfidenceOverhead, best_keep_confidence, KernelIsa::kBest,
                  HoleRule::kReference, Extra::kConfidence)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ConfidenceOverhead, best_confidence_rule, KernelIsa::kBest,
                  HoleRule::kConfidence, Extra::kNone)
    ->Unit(benchmark::kMillisecond);
// For scale: the never-win rule alone, the part of the confidence rule that is not the confidence.
BENCHMARK_CAPTURE(BM_ConfidenceOverhead, best_never_win, KernelIsa::kBest, HoleRule::kNeverWin,
                  Extra::kNone)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ConfidenceOverhead, baseline_keep_confidence, KernelIsa::kBaseline,
                  HoleRule::kReference, Extra::kConfidence)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FuseSweep, best_reference, KernelIsa::kBest, HoleRule::kReference,
                  Extra::kNone)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FuseSweep, best_reference_keep_confidence, KernelIsa::kBest,
                  HoleRule::kReference, Extra::kConfidence)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FuseSweep, best_confidence_rule, KernelIsa::kBest, HoleRule::kConfidence,
                  Extra::kNone)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FuseSweep, best_reference_all_signals, KernelIsa::kBest, HoleRule::kReference,
                  Extra::kSignals)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FuseSweep, baseline_reference, KernelIsa::kBaseline, HoleRule::kReference,
                  Extra::kNone)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FuseSweep, baseline_reference_keep_confidence, KernelIsa::kBaseline,
                  HoleRule::kReference, Extra::kConfidence)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace depth_hints
