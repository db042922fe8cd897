#include "cli_support.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>

#include "test_support.h"

namespace depth_hints::testing {

int RunDepthHints(const std::string& args, std::string* output) {
  return RunShell(DepthHintsBinary() + " " + args, output);
}

::testing::AssertionResult MakeSampleTree(const std::filesystem::path& dir, int frames,
                                          cv::Size size) {
  std::string output;
  const int status = RunDepthHints(fmt::format("sample --width {} --height {} --frames {} --out {}",
                                               size.width, size.height, frames, dir.string()),
                                   &output);
  if (status == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "depth-hints sample exited " << status << ":\n" << output;
}

std::string SampleInputs(const std::filesystem::path& dir) {
  return " --kitti-root " + dir.string() + " --split " + (dir / "split.txt").string();
}

::testing::AssertionResult MakeSampleStore(const std::filesystem::path& dir) {
  const ::testing::AssertionResult tree = MakeSampleTree(dir / "kitti", 2);
  if (!tree) return tree;
  std::string output;
  const int status = RunDepthHints("generate" + SampleInputs(dir / "kitti") + kSmallJob +
                                       " --out " + (dir / "store.h5").string(),
                                   &output);
  if (status == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "generate exited " << status << ":\n" << output;
}

bool TrainerBuilt() {
  return std::filesystem::exists(std::filesystem::path(DepthHintsBinary()).parent_path() /
                                 "depth-hints-train");
}

cv::Mat ReadNpyFloat(const std::filesystem::path& path, int height, int width) {
  std::ifstream file(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(file)), {});
  const size_t payload = static_cast<size_t>(height) * width * sizeof(float);
  cv::Mat values(height, width, CV_32F);
  if (bytes.size() < payload + 10 || bytes.compare(1, 5, "NUMPY") != 0) {
    ADD_FAILURE() << path << " is not a float32 .npy of " << height << "x" << width;
    return values;
  }
  std::memcpy(values.data, bytes.data() + bytes.size() - payload, payload);
  return values;
}

}  // namespace depth_hints::testing
