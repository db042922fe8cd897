// The memory this process uses, for the summaries jobs report.
#pragma once

namespace depth_hints {

// Peak resident memory of this process so far, in MiB (getrusage's ru_maxrss).
double PeakMemoryMiB();

// Makes glibc's malloc keep freed blocks of up to 64 MiB for reuse instead of returning them to
// the kernel: the per-image buffers are then not faulted in again for every image (measured on
// 32 KITTI images, one thread: 80,000 -> 19,000 page faults, about 8 % less CPU). The process
// still holds no more than its peak use.
void ReuseFreedMemory();

}  // namespace depth_hints
