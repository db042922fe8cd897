#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "commands.h"
#include "pipeline/benchmark.h"

namespace depth_hints::cli {

void AddBenchCommand(CLI::App& app, int* status) {
  struct Args {
    BenchmarkOptions options;
    std::string size = "1024x320";
    std::string matcher = NameOf(kDefaultMatcher);
  };
  auto args = std::make_shared<Args>();
  BenchmarkOptions& o = args->options;
  o.scratch_dir = (std::filesystem::temp_directory_path() / "depth_hints_bench").string();
  CLI::App* command = app.add_subcommand(
      "bench",
      "Time (a) the bare OpenCV SGBM runs on all cores, (b) the whole pipeline and (c) the bare "
      "native sweep on all cores");
  command->add_option("--kitti-root", o.kitti_root, "KITTI raw root")->required();
  command->add_option("--split", o.split_path, "split list of the frames to time")->required();
  command->add_option("--max-images", o.max_images, "first N images of the split (0: all)")
      ->capture_default_str();
  command->add_option("--images", o.max_images)->group("");  // its name before 0.3
  command->add_option("--size", args->size, "hint resolution WIDTHxHEIGHT")->capture_default_str();
  AddChoiceOption<MatcherKind>(command, "--matcher", &args->matcher,
                               "the matcher of the pipeline run (b)")
      ->capture_default_str();
  command->add_option("--threads", o.threads, "threads (0: all cores)")
      ->check(CountOrZero("all cores"))
      ->capture_default_str();
  command->add_option("--repeats", o.repeats, "alternate (a) and (b) this often; best counts")
      ->capture_default_str();
  command
      ->add_option("--scratch", o.scratch_dir,
                   "folder for the pipeline's store: new, empty, or bench's (it leaves a marker "
                   "file there)")
      ->capture_default_str();
  AddOverwriteOption(command, &o.overwrite);
  command->callback([args, status] {
    args->options.hint_size = ParseSize(args->size);
    args->options.matcher = RequireValueNamed<MatcherKind>(args->matcher, "matcher");
    const BenchmarkResult r = RunBenchmark(args->options);
    fmt::print("bench: {} images at {}, {} distinct SGBM runs each, {} thread{}\n", r.images,
               args->size, r.runs_per_image, r.threads, r.threads == 1 ? "" : "s");
    fmt::print("  (a) bare OpenCV SGBM runs            {:7.3f} images/s\n",
               r.sgbm_images_per_second);
    fmt::print("  (b) whole pipeline, {:6} matcher   {:7.3f} images/s   (b)/(a) {:5.2f}\n",
               args->matcher, r.pipeline_images_per_second,
               r.pipeline_images_per_second / r.sgbm_images_per_second);
    fmt::print(
        "  (c) bare native sweep, {:8} {:7.3f} images/s   (c)/(a) {:5.2f}   (b)/(c) {:5.2f}\n",
        r.native_kernels + " kernels", r.native_images_per_second,
        r.native_images_per_second / r.sgbm_images_per_second,
        r.pipeline_images_per_second / r.native_images_per_second);
    const StageSeconds& t = r.pipeline_stage_per_image;
    fmt::print(
        "  (b) per image, summed over threads: read {:.1f} ms, match {:.1f}, fuse {:.1f}, "
        "encode {:.1f}, write {:.1f}\n",
        1e3 * t.read, 1e3 * t.match, 1e3 * t.fuse, 1e3 * t.encode, 1e3 * t.write);
    fmt::print(
        "  one thread, per image: OpenCV SGBM {:.0f} ms, native {:.0f} ms ({:.2f}x), "
        "fusion {:.0f} ms\n",
        r.sgbm_ms_per_image, r.native_ms_per_image, r.sgbm_ms_per_image / r.native_ms_per_image,
        r.fuse_ms_per_image);
    fmt::print("  store {:.0f} KB per image, peak memory {:.0f} MiB\n", r.store_kb_per_image,
               r.peak_memory_mib);
    *status = kExitOk;
  });
}

}  // namespace depth_hints::cli
