// Speed of the synthetic street's renderer: both views of one frame (scene built once per frame,
// parallel over rows), at KITTI's 1242x375 with the default 3x3 supersampling and at the matcher
// tests' 1024x320 without it.
#include <benchmark/benchmark.h>

#include "synthetic/synthetic_sequence.h"

namespace depth_hints {
namespace {

void BM_RenderSyntheticFrame(benchmark::State& state) {
  SyntheticSequenceOptions options;
  options.num_frames = 1;
  options.width = static_cast<int>(state.range(0));
  options.height = static_cast<int>(state.range(1));
  options.supersampling = static_cast<int>(state.range(2));
  for (auto _ : state) {
    const SyntheticFrame frame = RenderSyntheticFrame(options, 0);
    benchmark::DoNotOptimize(frame.left.image.data);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RenderSyntheticFrame)
    ->ArgNames({"w", "h", "supersampling"})
    ->Args({1242, 375, 3})
    ->Args({1024, 320, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace depth_hints
