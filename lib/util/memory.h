// The memory this process uses, for the summaries jobs report.
#pragma once

namespace depth_hints {

// Peak resident memory of this process so far, in MiB (getrusage's ru_maxrss).
double PeakMemoryMiB();

}  // namespace depth_hints
