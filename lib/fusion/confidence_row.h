// The fusion's confidence pass over one row of a hint (fusion.cc): the buffers it reads, what the
// chosen signal needs from the sweep, and the pass itself. For fusion.cc only.
// Each call uses only its arguments (rows of one fusion, on one thread).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "fusion/fusion.h"
#include "fusion/fusion_kernels.h"

namespace depth_hints::fusion_internal {

// Per-row buffers and outputs of the confidence.
struct ConfidenceRow {
  const float* best = nullptr;
  const float* other = nullptr;      // with needs.runner_up
  const float* identity = nullptr;   // with needs.identity
  const float* hole = nullptr;       // with needs.hole
  uint8_t* agreement = nullptr;      // width counts (0 without needs.agreement)
  uint8_t* near_rounding = nullptr;  // scratch of width flags
};

// What the chosen confidence needs from the sweep beyond the winner's loss (all of it for the
// signals).
struct ConfidenceNeeds {
  bool any = false;        // a confidence is made at all
  bool runner_up = false;  // the lowest loss of another disparity (margin)
  bool identity = false;   // the unwarped loss (identity margin), one extra loss pass
  bool hole = false;       // the lowest loss of a hole candidate (hole margin)
  bool agreement = false;  // the runs within 1 px of the winner
};

// What the options need of the sweep.
ConfidenceNeeds NeedsOf(const FusionOptions& options);

// The confidence of row y of `hint` (0 where no hint) and, if asked, its signals.
void ConfidenceOfHintRow(const fusion_kernels::Kernels& kernels, const FusionInputs& inputs,
                         const std::vector<FusionCandidate>& candidates,
                         const ConfidenceNeeds& needs, int y, const ConfidenceRow& row,
                         FusedHint* hint);

}  // namespace depth_hints::fusion_internal
