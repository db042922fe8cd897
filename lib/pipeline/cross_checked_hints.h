// The hints of a loaded pair's sides with the left-right cross-check (generate --cross-check):
// each side is fused as never-win and kept by its hole rule (fusion/cross_check.h), checked
// against the other view's hint where that view is in the job, even when it is not made here.
#pragma once

#include <tbb/enumerable_thread_specific.h>

#include <vector>

#include "pipeline/hint_job.h"

namespace depth_hints {

// The hint of each of `sides` (one or two distinct sides of `pair`) under fusion.holes; side
// i is cross-checked with tolerance `max_pixels` where `checked[i]` (its other view is listed in
// the job: that view is fused too if it is not one of `sides`). Adds each hint's match and fuse
// times to `timings[i]`, the other view's to the side that needed it.
std::vector<FusedHint> MakeCrossCheckedHints(
    const StereoPair& pair, const std::vector<Side>& sides, const std::vector<bool>& checked,
    const SweepMatcher& matcher, const HintCamera& camera, const FusionOptions& fusion,
    float max_pixels, tbb::enumerable_thread_specific<FusionWorkspace>* workspaces,
    std::vector<HintTimings>* timings);

}  // namespace depth_hints
