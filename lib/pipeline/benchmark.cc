#include "pipeline/benchmark.h"

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>

#include "dataset/split_list.h"
#include "pipeline/generate_pipeline.h"
#include "pipeline/hint_job.h"
#include "util/memory.h"
#include "util/output_file.h"
#include "util/timing.h"

namespace depth_hints {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

BenchmarkResult RunBenchmark(const BenchmarkOptions& options) {
  namespace fs = std::filesystem;
  const SplitList split = ReadSplitList(options.split_path);
  std::vector<ImageId> images;
  for (const SplitLine& line : split.lines) {
    if (!line.id) throw std::runtime_error(line.error);
    if (options.max_images > 0 && images.size() == options.max_images) break;
    images.push_back(*line.id);
  }
  if (images.empty()) throw std::runtime_error("the benchmark split lists no images");
  OutputRule scratch_rule;  // the scratch folder is bench's: its files are replaced
  scratch_rule.job = JobIdentity("bench", "");
  scratch_rule.overwrite = true;
  FileSet inputs;
  inputs.Add(options.split_path, "the split list");
  scratch_rule.inputs = &inputs;
  ClaimOutputFolder(options.scratch_dir, scratch_rule.job, options.overwrite);
  const std::string bench_split = (fs::path(options.scratch_dir) / "bench_split.txt").string();
  WriteSplitList(bench_split, images, scratch_rule);

  BenchmarkResult result;
  result.images = images.size();
  result.threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  const SweepMatcher opencv(options.sweep, MatcherKind::kOpenCv);
  const SweepMatcher native(options.sweep, MatcherKind::kNative);
  const SweepMatcher matcher(options.sweep, options.matcher);  // that of (b)
  result.runs_per_image = matcher.plan().setting_of_run.size();
  result.native_kernels = BestKernelIsaName();
  const HintCamera camera =
      HintCamera::Reference(options.hint_size.width, options.hint_size.height);

  std::vector<StereoPair> pairs;
  for (const ImageId& id : images) {
    pairs.push_back(LoadStereoPair(options.kitti_root, id, options.hint_size));
  }

  // One thread: both matchers and the fusion of the first image, for the per-image costs.
  {
    tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    FusionWorkspace workspace;
    HintTimings timings;
    MakeHint(pairs[0], images[0].side, matcher, camera, {}, &workspace, &timings);  // warm-up
    timings = {};
    MakeHint(pairs[0], images[0].side, matcher, camera, {}, &workspace, &timings);
    result.fuse_ms_per_image = 1e3 * timings.fuse;
    const auto time_matcher = [&](const SweepMatcher& m) {
      m.MatchAll(pairs[0].left, pairs[0].right, images[0].side);  // warm-up
      const auto start = Clock::now();
      m.MatchAll(pairs[0].left, pairs[0].right, images[0].side);
      return 1e3 * SecondsSince(start);
    };
    result.sgbm_ms_per_image = time_matcher(opencv);
    result.native_ms_per_image = time_matcher(native);
  }

  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, result.threads);
  const size_t work_items = images.size() * result.runs_per_image;
  double best_sgbm = 1e300, best_pipeline = 1e300, best_native = 1e300;
  for (int repeat = 0; repeat < std::max(1, options.repeats); ++repeat) {
    const auto sgbm_start = Clock::now();
    tbb::parallel_for(size_t{0}, work_items, [&](size_t item) {
      const size_t image = item / result.runs_per_image;
      const int run = static_cast<int>(item % result.runs_per_image);
      opencv.MatchRun(run, pairs[image].left, pairs[image].right, images[image].side);
    });
    best_sgbm = std::min(best_sgbm, SecondsSince(sgbm_start));

    // (c): the native sweep does all runs of an image in one pass; images in parallel.
    const auto native_start = Clock::now();
    tbb::parallel_for(size_t{0}, images.size(), [&](size_t image) {
      native.MatchAll(pairs[image].left, pairs[image].right, images[image].side);
    });
    best_native = std::min(best_native, SecondsSince(native_start));

    GenerateOptions generate;
    generate.kitti_root = options.kitti_root;
    generate.split_path = bench_split;
    generate.out_path = (fs::path(options.scratch_dir) / "bench_store.h5").string();
    generate.hint_size = options.hint_size;
    generate.sweep = options.sweep;
    generate.matcher = options.matcher;
    generate.threads = result.threads;
    generate.restart = true;    // every repeat makes every image: no resuming, no keeping the store
    generate.overwrite = true;  // its summary, in bench's own folder
    const GenerateSummary summary = RunGenerate(generate, nullptr);
    if (summary.was_complete || summary.images_resumed > 0) {
      throw std::logic_error("the benchmark's pipeline run reused an earlier run's work");
    }
    if (summary.images_failed > 0) {
      throw std::runtime_error(fmt::format("{} benchmark images failed, first: {}",
                                           summary.images_failed, summary.failures.front().reason));
    }
    if (summary.wall_seconds < best_pipeline) {
      best_pipeline = summary.wall_seconds;
      const double per_image = 1.0 / static_cast<double>(summary.images_done);
      const StageSeconds& t = summary.stage_seconds;
      result.pipeline_stage_per_image = {t.read * per_image, t.match * per_image,
                                         t.fuse * per_image, t.encode * per_image,
                                         t.write * per_image};
    }
    result.store_kb_per_image = summary.store_bytes / 1e3 / summary.images_done;
  }
  result.sgbm_images_per_second = images.size() / best_sgbm;
  result.pipeline_images_per_second = images.size() / best_pipeline;
  result.native_images_per_second = images.size() / best_native;
  result.peak_memory_mib = PeakMemoryMiB();
  return result;
}

}  // namespace depth_hints
