// Google Benchmark of the sweep matchers on one image side (not a test; built in Release):
// OpenCV's 8 distinct reference runs one after another against the native kernels (both
// instruction sets), on one thread; and OpenCV's speckle filter against ours on one run's
// disparities. Run: build/tests/stereo_benchmarks [--benchmark_filter=...].
// Uses the first shared KITTI pair at 1024x320, or the synthetic street without ../shared.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "image/image_io.h"
#include "image/pillow_resize.h"
#include "stereo/sgbm_sweep.h"
#include "stereo/speckle_filter.h"
#include "synthetic_pair.h"

namespace depth_hints {
namespace {

std::pair<cv::Mat, cv::Mat> BenchmarkPair() {
  const std::filesystem::path dir = std::filesystem::path(DEPTH_HINTS_SHARED_DIR) /
                                    "data/kitti_raw/2011_09_26/2011_09_26_drive_0001_sync";
  const std::filesystem::path left = dir / "image_02/data/0000000025.png";
  const std::filesystem::path right = dir / "image_03/data/0000000025.png";
  if (std::filesystem::exists(left) && std::filesystem::exists(right)) {
    return {PillowLanczosResize(ReadRgbImage(left.string()), {1024, 320}),
            PillowLanczosResize(ReadRgbImage(right.string()), {1024, 320})};
  }
  return testing::SyntheticRgbPair(1024, 320);
}

void MatchSweep(benchmark::State& state, MatcherKind kind, KernelIsa isa) {
  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  cv::setNumThreads(1);
  const auto [left, right] = BenchmarkPair();
  const SweepMatcher matcher(SweepConfig::Reference(), kind, isa);
  for (auto _ : state) {
    benchmark::DoNotOptimize(matcher.MatchAll(left, right, Side::kLeft));
  }
  state.SetItemsProcessed(state.iterations());  // image sides
}

BENCHMARK_CAPTURE(MatchSweep, opencv, MatcherKind::kOpenCv, KernelIsa::kBest)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(MatchSweep, native_best, MatcherKind::kNative, KernelIsa::kBest)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(MatchSweep, native_baseline, MatcherKind::kNative, KernelIsa::kBaseline)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The speckle filter's input in compute(): a reference run's disparities after the 3x3 median,
// before the speckle filter (block size 3, 96 disparities).
cv::Mat UnfilteredDisparity() {
  const auto [left, right] = BenchmarkPair();
  const SgbmCommonParams c = SweepConfig::Reference().common;
  const cv::Ptr<cv::StereoSGBM> sgbm =
      cv::StereoSGBM::create(c.min_disparity, 96, 3, c.p1, c.p2, c.disp12_max_diff,
                             c.pre_filter_cap, c.uniqueness_ratio, 0, 0, cv::StereoSGBM::MODE_SGBM);
  cv::Mat disparity;
  sgbm->compute(left, right, disparity);  // medianBlur included, speckle filter off
  return disparity;
}

template <typename Filter>
void FilterSpecklesOf(benchmark::State& state, const Filter& filter) {
  const cv::Mat unfiltered = UnfilteredDisparity();
  const SgbmCommonParams c = SweepConfig::Reference().common;
  cv::Mat disparity;
  for (auto _ : state) {
    state.PauseTiming();
    unfiltered.copyTo(disparity);
    state.ResumeTiming();
    filter(disparity, static_cast<int16_t>((c.min_disparity - 1) * 16), c.speckle_window_size,
           16 * c.speckle_range);
  }
  state.SetItemsProcessed(state.iterations());  // disparity maps
}

void SpeckleFilterOpenCv(benchmark::State& state) {
  cv::Mat buffer;
  FilterSpecklesOf(state, [&](cv::Mat& disparity, int16_t new_value, int pixels, int difference) {
    cv::filterSpeckles(disparity, new_value, pixels, difference, buffer);
  });
}

void SpeckleFilterNative(benchmark::State& state) {
  SpeckleWorkspace workspace;
  FilterSpecklesOf(state, [&](cv::Mat& disparity, int16_t new_value, int pixels, int difference) {
    FilterSpeckles(disparity, new_value, pixels, difference, &workspace);
  });
}

BENCHMARK(SpeckleFilterOpenCv)->Unit(benchmark::kMicrosecond);
BENCHMARK(SpeckleFilterNative)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace depth_hints
