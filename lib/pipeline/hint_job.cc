#include "pipeline/hint_job.h"

#include <chrono>
#include <utility>

namespace depth_hints {

FusedHint MakeHint(const StereoPair& pair, Side side, const SweepMatcher& matcher,
                   const HintCamera& camera, const FusionOptions& fusion,
                   FusionWorkspace* workspace, HintTimings* timings, const FusionCandidate* extra,
                   bool run_sweep, std::vector<FusionCandidate>* fused_candidates) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<cv::Mat> runs =
      run_sweep ? matcher.MatchAll(pair.left, pair.right, side) : std::vector<cv::Mat>{};
  const auto matched = std::chrono::steady_clock::now();
  std::vector<FusionCandidate> candidates;
  for (size_t run = 0; run < runs.size(); ++run) {
    candidates.push_back({runs[run], static_cast<uint8_t>(matcher.plan().setting_of_run[run])});
  }
  if (extra != nullptr) candidates.push_back(*extra);
  FusedHint hint =
      FuseCandidates(HintFusionInputs(pair, side, camera, fusion), candidates, workspace);
  if (timings != nullptr) {
    const auto fused = std::chrono::steady_clock::now();
    timings->match += std::chrono::duration<double>(matched - start).count();
    timings->fuse += std::chrono::duration<double>(fused - matched).count();
  }
  if (fused_candidates != nullptr) *fused_candidates = std::move(candidates);
  return hint;
}

FusionInputs HintFusionInputs(const StereoPair& pair, Side side, const HintCamera& camera,
                              const FusionOptions& fusion) {
  FusionInputs inputs;
  inputs.base_rgb = side == Side::kLeft ? pair.left : pair.right;
  inputs.lookup_rgb = side == Side::kLeft ? pair.right : pair.left;
  inputs.side = side;
  inputs.camera = camera;
  inputs.options = fusion;
  inputs.inverse_intrinsics = camera.WarpInverseIntrinsics();
  return inputs;
}

}  // namespace depth_hints
