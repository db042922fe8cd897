#include "pipeline/cross_checked_hints.h"

#include <tbb/parallel_for.h>

#include <chrono>
#include <stdexcept>

#include "fusion/consistent_candidates.h"
#include "fusion/cross_check.h"

namespace depth_hints {

std::vector<FusedHint> MakeCrossCheckedHints(
    const StereoPair& pair, const std::vector<Side>& sides, const std::vector<bool>& checked,
    const SweepMatcher& matcher, const HintCamera& camera, const FusionOptions& fusion,
    float max_pixels, tbb::enumerable_thread_specific<FusionWorkspace>* workspaces,
    std::vector<HintTimings>* timings) {
  if (sides.size() != checked.size() || timings->size() != sides.size() || sides.empty() ||
      sides.size() > 2 || (sides.size() == 2 && sides[0] == sides[1])) {
    throw std::invalid_argument("cross-checked hints need one or two distinct sides");
  }
  // The views fused (as never-win, with what the hole rules need), and for each the side of
  // `sides` its time goes to.
  std::vector<Side> views = sides;
  std::vector<size_t> owner = {0, 1};
  for (size_t i = 0; i < sides.size(); ++i) {
    if (checked[i] && sides.size() == 1) {
      views.push_back(OtherSide(sides[i]));
      owner[1] = i;
    }
  }
  FusionOptions never_win = fusion;
  never_win.holes = {HoleRule::kNeverWin, 0};
  never_win.keep_confidence = true;
  never_win.keep_reference_rule = true;
  std::vector<FusedHint> fused(views.size());
  std::vector<std::vector<FusionCandidate>> candidates(views.size());
  std::vector<HintTimings> view_timings(views.size());
  tbb::parallel_for(size_t{0}, views.size(), [&](size_t view) {
    fused[view] = MakeHint(pair, views[view], matcher, camera, never_win, &workspaces->local(),
                           &view_timings[view], nullptr, true, &candidates[view]);
  });
  for (size_t view = 0; view < views.size(); ++view) {
    (*timings)[owner[view]].match += view_timings[view].match;
    (*timings)[owner[view]].fuse += view_timings[view].fuse;
  }
  std::vector<cv::Mat> passes(sides.size());
  for (size_t i = 0; i < sides.size(); ++i) {
    if (checked[i]) {
      passes[i] =
          CrossCheckPasses(fused[i].disparity, fused[1 - i].disparity, sides[i], max_pixels);
    }
  }
  if (fusion.holes.rule == HoleRule::kCrossCheck) {
    // Consistent-candidate fusion of the hints that fail, against the other view's first hint.
    std::vector<FusedHint> refused(sides.size());
    tbb::parallel_for(size_t{0}, sides.size(), [&](size_t i) {
      if (!checked[i]) return;
      const auto start = std::chrono::steady_clock::now();
      const cv::Mat refuse = (fused[i].disparity > 0) & (passes[i] == 0);
      refused[i] = FuseCandidates(
          HintFusionInputs(pair, sides[i], camera, never_win),
          ConsistentCandidates(candidates[i], fused[1 - i].disparity, refuse, sides[i], max_pixels),
          &workspaces->local());
      (*timings)[i].fuse +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    });
    for (size_t i = 0; i < sides.size(); ++i) {
      if (checked[i]) AdoptConsistentHints(refused[i], &fused[i], &passes[i]);
    }
  }
  std::vector<FusedHint> hints;
  for (size_t i = 0; i < sides.size(); ++i) {
    hints.push_back(SelectCheckedHint(std::move(fused[i]), passes[i], fusion.holes.rule,
                                      static_cast<uint8_t>(fusion.holes.min_confidence),
                                      fusion.keep_confidence));
  }
  return hints;
}

}  // namespace depth_hints
