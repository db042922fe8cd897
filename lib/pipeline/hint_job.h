// The work of one image: match the sweep on its loaded stereo pair (image/stereo_pair.h), fuse.
#pragma once

#include <vector>

#include "dataset/hint_camera.h"
#include "dataset/image_id.h"
#include "fusion/fusion.h"
#include "image/stereo_pair.h"
#include "stereo/sgbm_sweep.h"

namespace depth_hints {

// Seconds spent in each step of MakeHint.
struct HintTimings {
  double match = 0.0;
  double fuse = 0.0;
};

// The fused hint of `side` of a loaded pair, fused with `fusion` in `workspace` (one per
// thread), warping with camera.WarpInverseIntrinsics(); adds its step times to `timings` if given.
// `extra` (generate --extra-candidates) competes after the sweep's candidates; without
// `run_sweep` (--no-sweep) it is the only candidate. The candidates fused are moved to
// `candidates` if given.
FusedHint MakeHint(const StereoPair& pair, Side side, const SweepMatcher& matcher,
                   const HintCamera& camera, const FusionOptions& fusion,
                   FusionWorkspace* workspace, HintTimings* timings = nullptr,
                   const FusionCandidate* extra = nullptr, bool run_sweep = true,
                   std::vector<FusionCandidate>* candidates = nullptr);

// What FuseCandidates needs to fuse candidates of `side` of a loaded pair.
FusionInputs HintFusionInputs(const StereoPair& pair, Side side, const HintCamera& camera,
                              const FusionOptions& fusion);

}  // namespace depth_hints
