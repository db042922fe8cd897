// Google Benchmark of the sweep matchers on one image side (not a test; built in Release):
// OpenCV's 8 distinct reference runs one after another against the native kernels (both
// instruction sets), on one thread. Run: build/tests/stereo_benchmarks [--benchmark_filter=...].
// Uses the first shared KITTI pair at 1024x320, or the synthetic street without ../shared.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "image/image_io.h"
#include "image/pillow_resize.h"
#include "stereo/sgbm_sweep.h"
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

}  // namespace
}  // namespace depth_hints
