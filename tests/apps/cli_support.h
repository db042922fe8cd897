// Helpers for tests that run the depth-hints binary on real or synthetic data.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace depth_hints::testing {

// Runs `depth-hints ARGS`; returns the exit status and puts stdout+stderr in *output.
int RunDepthHints(const std::string& args, std::string* output);

// The small job most CLI tests run: 256x80 hints from a 3-setting sweep, quietly.
inline constexpr char kSmallJob[] = " --quiet --size 256x80 --sweep 1x32,3x32,3x48";

// Writes the synthetic KITTI raw tree of `depth-hints sample` (`frames` frames of `size`, its
// split list DIR/split.txt) into `dir`; a failure carries the command's output.
::testing::AssertionResult MakeSampleTree(const std::filesystem::path& dir, int frames,
                                          cv::Size size = {320, 100});
// " --kitti-root DIR --split DIR/split.txt": the inputs of generate for such a tree.
std::string SampleInputs(const std::filesystem::path& dir);
// A sample tree of 2 frames in DIR/kitti and its store DIR/store.h5 (kSmallJob).
::testing::AssertionResult MakeSampleStore(const std::filesystem::path& dir);
// Whether depth-hints-train (LibTorch) is built beside depth-hints.
bool TrainerBuilt();

// The float32 payload of a (1,H,W) or (H,W) .npy file as an H x W CV_32F matrix.
cv::Mat ReadNpyFloat(const std::filesystem::path& path, int height, int width);

}  // namespace depth_hints::testing
