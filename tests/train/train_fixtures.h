// Small synthetic stereo batches for the trainer's tests, from the synthetic street generator.
#pragma once

#include <torch/torch.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "dataset/split_list.h"
#include "pipeline/generate_pipeline.h"
#include "synthetic/synthetic_sequence.h"
#include "train/stereo_losses.h"
#include "train/training_data.h"

namespace depth_hints::testing {

inline torch::Tensor RgbTensor(const cv::Mat& bgr) {
  cv::Mat rgb, scaled;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  rgb.convertTo(scaled, CV_32FC3, 1.0 / 255.0);
  return torch::from_blob(scaled.data, {1, scaled.rows, scaled.cols, 3}, torch::kFloat32)
      .permute({0, 3, 1, 2})
      .clone();
}

inline torch::Tensor MapTensor(const cv::Mat& map) {
  cv::Mat contiguous = map.clone();
  return torch::from_blob(contiguous.data, {1, 1, map.rows, map.cols}, torch::kFloat32).clone();
}

// Depth in the hints' units (fx = 0.58 W, baseline 0.1) of a true disparity in pixels.
inline torch::Tensor DepthOfDisparity(const torch::Tensor& disparity, int width) {
  return (0.58f * static_cast<float>(width) * 0.1f) / disparity;
}

// Both views of frame 0 of a synthetic street at width x height as a batch of 2: the left view
// based (source: right) and the right view based (source: left). hint = the true depth.
inline TrainingBatch SyntheticPairBatch(int width, int height, uint32_t seed = 3) {
  SyntheticSequenceOptions options;
  options.width = width;
  options.height = height;
  options.num_frames = 1;
  options.seed = seed;
  options.supersampling = 2;
  const SyntheticFrame frame = RenderSyntheticFrame(options, 0);
  const torch::Tensor left = RgbTensor(frame.left.image), right = RgbTensor(frame.right.image);
  TrainingBatch batch;
  batch.stereo.target = torch::cat({left, right});
  batch.stereo.source = torch::cat({right, left});
  batch.network_input = batch.stereo.target;
  batch.stereo.baseline = torch::tensor({-0.1f, 0.1f});
  batch.stereo.hint = torch::cat({DepthOfDisparity(MapTensor(frame.left.disparity), width),
                                  DepthOfDisparity(MapTensor(frame.right.disparity), width)});
  return batch;
}

// A `frames`-frame synthetic drive of `size` under `root` (KITTI raw layout, split.txt) with its
// hint store hints.h5 (with /hints/confidence when `keep_confidence`); the training data
// options that read them at that size.
inline TrainingDataOptions WriteSyntheticDrive(const std::filesystem::path& root, int frames,
                                               cv::Size size, bool keep_confidence = false) {
  SyntheticSequenceOptions options;
  options.width = size.width;
  options.height = size.height;
  options.num_frames = frames;
  options.supersampling = 1;
  WriteSplitList((root / "split.txt").string(), WriteSyntheticSequence(root.string(), options));
  GenerateOptions generate;
  generate.kitti_root = root.string();
  generate.split_path = (root / "split.txt").string();
  generate.out_path = (root / "hints.h5").string();
  generate.hint_size = size;
  generate.fusion.keep_confidence = keep_confidence;
  RunGenerate(generate, nullptr);
  TrainingDataOptions data;
  data.kitti_root = root.string();
  data.split_path = (root / "split.txt").string();
  data.hint_store = (root / "hints.h5").string();
  data.size = size;
  return data;
}

}  // namespace depth_hints::testing
