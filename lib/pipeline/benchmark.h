// `bench`: on the same frames, in one run, (a) the bare distinct OpenCV SGBM runs on all cores,
// (b) the whole generate pipeline with the chosen matcher, (c) the bare native sweep on all
// cores, and their ratios to (a).
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "pipeline/generate_pipeline.h"
#include "stereo/sgbm_sweep.h"
#include "stereo/sweep_config.h"

namespace depth_hints {

struct BenchmarkOptions {
  std::string kitti_root;
  std::string split_path;
  size_t max_images = 0;  // first N images of the split (0: all)
  cv::Size hint_size{1024, 320};
  SweepConfig sweep = SweepConfig::Reference();
  MatcherKind matcher = kDefaultMatcher;  // of (b)
  int threads = 0;                        // 0: all cores
  int repeats = 1;  // (a), (b) and (c) alternate this many times; the best time of each counts
  std::string scratch_dir;  // where (b) writes its store: new, empty or bench's (its marker)
  bool overwrite = false;   // write into a scratch folder holding other files too
};

struct BenchmarkResult {
  size_t images = 0;
  size_t runs_per_image = 0;  // distinct SGBM runs
  int threads = 0;
  double sgbm_images_per_second = 0;      // (a)
  double pipeline_images_per_second = 0;  // (b), reading, matching, fusing, writing
  StageSeconds pipeline_stage_per_image;  // (b)'s fastest run, summed over threads
  double native_images_per_second = 0;    // (c)
  std::string native_kernels;             // "avx2" or "baseline"
  double fuse_ms_per_image = 0;           // fusion alone, one thread
  double sgbm_ms_per_image = 0;           // all distinct OpenCV SGBM runs of one image, one thread
  double native_ms_per_image = 0;         // the native sweep of one image, one thread
  double store_kb_per_image = 0;
  double peak_memory_mib = 0;
};

// Throws like RunGenerate on bad options or input; images of the split must all be readable.
BenchmarkResult RunBenchmark(const BenchmarkOptions& options);

}  // namespace depth_hints
