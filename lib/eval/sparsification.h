// Sparsification curves of a per-pixel confidence: the mean error of the pixels kept as the
// least confident are removed first, against the oracle that removes the truly worst first,
// and the area between the two (AUSE; 0 = the confidence orders pixels as their errors do).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace depth_hints {

// One scored pixel: its confidence (1..255, higher = more likely right) and its error.
struct ConfidenceSample {
  uint8_t confidence = 0;
  float error = 0.f;
};

struct SparsificationCurve {
  std::vector<double> removed;  // share of pixels removed: 0, 1/steps, ..., (steps-1)/steps
  std::vector<double> error;    // mean error of the kept pixels, least confident removed first
  std::vector<double> oracle;   // the same, largest errors removed first
  double ause = 0.0;  // area between error and oracle over removed in [0, (steps-1)/steps]
  double aurc = 0.0;  // area under error over the same range
  size_t pixels = 0;
};

// Pixels of equal confidence are removed together in expectation (their mean error), so the
// order of the samples does not matter. All NaN (and pixels 0) for no samples.
SparsificationCurve Sparsify(std::vector<ConfidenceSample> samples, int steps = 20);

// The removed share at which the least confident pixels below `confidence` are gone.
double RemovedShareBelow(const std::vector<ConfidenceSample>& samples, uint8_t confidence);

}  // namespace depth_hints
