#include "pipeline/hint_job.h"

#include <fmt/format.h>

#include <chrono>

#include "dataset/kitti_layout.h"
#include "image/image_io.h"
#include "image/pillow_resize.h"

namespace depth_hints {
namespace {

// The path of the image of `camera`; throws InputError when there is none.
std::string FindCamera(const std::string& kitti_root, const ImageId& id, Side camera) {
  const std::optional<std::string> path =
      FindKittiImage(kitti_root, id.sequence, id.frame, camera);
  if (!path) {
    throw InputError(fmt::format("missing image {}.png (nor .jpg)",
                                 KittiImageStem(kitti_root, id.sequence, id.frame, camera)));
  }
  return *path;
}

cv::Mat ReadImage(const std::string& path) {
  try {
    return ReadRgbImage(path);
  } catch (const ImageError& error) {
    throw InputError(error.what());
  }
}

}  // namespace

StereoPair LoadStereoPairFiles(const std::string& left_path, const std::string& right_path,
                               cv::Size hint_size) {
  StereoPair pair;
  const cv::Mat left = ReadImage(left_path);
  const cv::Mat right = ReadImage(right_path);
  if (left.size() != right.size()) {
    throw InputError(fmt::format("left and right images differ in size ({}x{} vs {}x{}): {} / {}",
                                 left.cols, left.rows, right.cols, right.rows, left_path,
                                 right_path));
  }
  pair.source_size = left.size();
  pair.left = PillowLanczosResize(left, hint_size);
  pair.right = PillowLanczosResize(right, hint_size);
  return pair;
}

StereoPair LoadStereoPair(const std::string& kitti_root, const ImageId& id, cv::Size hint_size) {
  return LoadStereoPairFiles(FindCamera(kitti_root, id, Side::kLeft),
                             FindCamera(kitti_root, id, Side::kRight), hint_size);
}

FusedHint MakeHint(const StereoPair& pair, Side side, const SweepMatcher& matcher,
                   const HintCamera& camera, const FusionOptions& fusion,
                   FusionWorkspace* workspace, HintTimings* timings) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<cv::Mat> runs = matcher.MatchAll(pair.left, pair.right, side);
  const auto matched = std::chrono::steady_clock::now();
  std::vector<FusionCandidate> candidates;
  for (size_t run = 0; run < runs.size(); ++run) {
    candidates.push_back({runs[run], static_cast<uint8_t>(matcher.plan().setting_of_run[run])});
  }
  FusionInputs inputs;
  inputs.base_rgb = side == Side::kLeft ? pair.left : pair.right;
  inputs.lookup_rgb = side == Side::kLeft ? pair.right : pair.left;
  inputs.side = side;
  inputs.camera = camera;
  inputs.options = fusion;
  inputs.inverse_intrinsics = camera.WarpInverseIntrinsics();
  FusedHint hint = FuseCandidates(inputs, candidates, workspace);
  if (timings != nullptr) {
    const auto fused = std::chrono::steady_clock::now();
    timings->match += std::chrono::duration<double>(matched - start).count();
    timings->fuse += std::chrono::duration<double>(fused - matched).count();
  }
  return hint;
}

}  // namespace depth_hints
