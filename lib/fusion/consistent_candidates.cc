#include "fusion/consistent_candidates.h"

#include <stdexcept>

#include "fusion/cross_check.h"

namespace depth_hints {

std::vector<FusionCandidate> ConsistentCandidates(const std::vector<FusionCandidate>& candidates,
                                                  const cv::Mat& other_disparity,
                                                  const cv::Mat& refuse, Side side,
                                                  float max_pixels) {
  std::vector<FusionCandidate> consistent;
  for (const FusionCandidate& candidate : candidates) {
    if (refuse.type() != CV_8UC1 || refuse.size() != candidate.disparity.size()) {
      throw std::invalid_argument("consistent candidates need a CV_8UC1 mask of the hint's size");
    }
    cv::Mat disparity = cv::Mat::zeros(candidate.disparity.size(), CV_16SC1);
    const cv::Mat passes = CrossCheckPasses(candidate.disparity, other_disparity, side, max_pixels);
    candidate.disparity.copyTo(disparity, passes & refuse);
    consistent.push_back({disparity, candidate.setting});
  }
  return consistent;
}

size_t AdoptConsistentHints(const FusedHint& refused, FusedHint* fused, cv::Mat* passes) {
  size_t adopted = 0;
  for (int y = 0; y < fused->disparity.rows; ++y) {
    const int16_t* new_disparity = refused.disparity.ptr<int16_t>(y);
    for (int x = 0; x < fused->disparity.cols; ++x) {
      if (new_disparity[x] <= 0) continue;
      fused->disparity.at<int16_t>(y, x) = new_disparity[x];
      fused->setting.at<uint8_t>(y, x) = refused.setting.at<uint8_t>(y, x);
      fused->confidence.at<uint8_t>(y, x) = refused.confidence.at<uint8_t>(y, x);
      fused->reference_keeps.at<uint8_t>(y, x) = refused.reference_keeps.at<uint8_t>(y, x);
      passes->at<uint8_t>(y, x) = 1;
      ++adopted;
    }
  }
  return adopted;
}

}  // namespace depth_hints
