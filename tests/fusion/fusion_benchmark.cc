// Speed of the fusion kernel (warp, DSSIM + L1, argmin) per image side at the reference's hint
// size, with as many candidates as the reference's sweep has distinct runs (8) and fewer.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "fusion/fusion.h"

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

}  // namespace
}  // namespace depth_hints
