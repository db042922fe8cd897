// Renders both views of one frame of a built street, parallel over rows (internal to
// lib/synthetic).
// A Scene is only read while rendering: RenderFrame may run on many threads at once.
#pragma once

#include "synthetic/scene.h"

namespace depth_hints::synthetic {

// Throws std::invalid_argument when frame is not in 0 .. num_frames - 1.
SyntheticFrame RenderFrame(const Scene& scene, const SyntheticSequenceOptions& options, int frame);

}  // namespace depth_hints::synthetic
