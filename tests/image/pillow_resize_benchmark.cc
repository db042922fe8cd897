// Speed of the Pillow-exact LANCZOS resize on the reference's own case: a KITTI-sized RGB image
// (1242x375) to the hint resolution (1024x320), and the trainer's smaller sizes.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "image/pillow_resize.h"

namespace depth_hints {
namespace {

void BM_PillowLanczosResize(benchmark::State& state) {
  const cv::Size source(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const cv::Size target(static_cast<int>(state.range(2)), static_cast<int>(state.range(3)));
  cv::Mat rgb(source, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(rgb, cv::RNG::UNIFORM, 0, 256);
  for (auto _ : state) {
    cv::Mat resized = PillowLanczosResize(rgb, target);
    benchmark::DoNotOptimize(resized.data);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["output_Mpx/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * target.area() / 1e6, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PillowLanczosResize)
    ->ArgNames({"src_w", "src_h", "dst_w", "dst_h"})
    ->Args({1242, 375, 1024, 320})  // KITTI raw to the reference's hint size
    ->Args({1242, 375, 640, 192})   // KITTI raw to monodepth2's training size
    ->Args({1024, 320, 192, 64})    // hint size to the training proof's size
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace depth_hints
