#include "eval/sparsification.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace depth_hints {
namespace {

// Mean error of the samples after removing the first `removed` of `sorted` (sorted so that the
// ones to remove first come first), where `groups` holds [begin, end) of runs removed together.
double KeptMean(const std::vector<float>& sorted, const std::vector<double>& prefix,
                const std::vector<std::pair<size_t, size_t>>& groups, size_t removed) {
  const size_t n = sorted.size();
  if (removed >= n) return std::numeric_limits<double>::quiet_NaN();
  // The group the cut falls into: its removed part counts at the group's mean error.
  const auto group = std::upper_bound(
      groups.begin(), groups.end(), removed,
      [](size_t value, const std::pair<size_t, size_t>& g) { return value < g.second; });
  double removed_sum = prefix[removed];
  if (group != groups.end() && group->first < removed) {
    const size_t count = group->second - group->first;
    const double mean = (prefix[group->second] - prefix[group->first]) / count;
    removed_sum = prefix[group->first] + mean * static_cast<double>(removed - group->first);
  }
  return (prefix[n] - removed_sum) / static_cast<double>(n - removed);
}

std::vector<double> PrefixSums(const std::vector<float>& values) {
  std::vector<double> prefix(values.size() + 1, 0.0);
  for (size_t i = 0; i < values.size(); ++i) prefix[i + 1] = prefix[i] + values[i];
  return prefix;
}

}  // namespace

SparsificationCurve Sparsify(std::vector<ConfidenceSample> samples, int steps) {
  SparsificationCurve curve;
  curve.pixels = samples.size();
  const size_t n = samples.size();
  std::sort(samples.begin(), samples.end(),
            [](const ConfidenceSample& a, const ConfidenceSample& b) {
              return a.confidence < b.confidence;
            });
  std::vector<float> by_confidence(n), by_error(n);
  std::vector<std::pair<size_t, size_t>> groups;
  for (size_t i = 0; i < n; ++i) {
    by_confidence[i] = samples[i].error;
    by_error[i] = samples[i].error;
    if (groups.empty() || samples[groups.back().first].confidence != samples[i].confidence) {
      groups.push_back({i, i + 1});
    } else {
      groups.back().second = i + 1;
    }
  }
  std::sort(by_error.begin(), by_error.end(), std::greater<float>());
  const std::vector<double> prefix_confidence = PrefixSums(by_confidence);
  const std::vector<double> prefix_error = PrefixSums(by_error);
  std::vector<std::pair<size_t, size_t>> singletons;  // the oracle removes pixel by pixel
  for (int step = 0; step < steps; ++step) {
    const double share = static_cast<double>(step) / steps;
    const size_t removed = static_cast<size_t>(std::llround(share * static_cast<double>(n)));
    curve.removed.push_back(share);
    curve.error.push_back(KeptMean(by_confidence, prefix_confidence, groups, removed));
    curve.oracle.push_back(KeptMean(by_error, prefix_error, singletons, removed));
  }
  if (n == 0) {
    curve.ause = curve.aurc = std::numeric_limits<double>::quiet_NaN();
    return curve;
  }
  for (size_t i = 1; i < curve.removed.size(); ++i) {
    const double width = curve.removed[i] - curve.removed[i - 1];
    const double gap_left = curve.error[i - 1] - curve.oracle[i - 1];
    const double gap_right = curve.error[i] - curve.oracle[i];
    curve.ause += width * (gap_left + gap_right) / 2;
    curve.aurc += width * (curve.error[i - 1] + curve.error[i]) / 2;
  }
  return curve;
}

double RemovedShareBelow(const std::vector<ConfidenceSample>& samples, uint8_t confidence) {
  if (samples.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto below = std::count_if(samples.begin(), samples.end(), [&](const ConfidenceSample& s) {
    return s.confidence < confidence;
  });
  return static_cast<double>(below) / static_cast<double>(samples.size());
}

}  // namespace depth_hints
