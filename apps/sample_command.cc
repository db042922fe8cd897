#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "commands.h"
#include "dataset/split_list.h"
#include "synthetic/synthetic_sequence.h"
#include "util/output_file.h"

namespace depth_hints::cli {

void AddSampleCommand(CLI::App& app, int* status) {
  struct Args {
    std::string out_dir;
    std::string split_path;
    SyntheticSequenceOptions options;
    bool overwrite = false;
  };
  auto args = std::make_shared<Args>();
  SyntheticSequenceOptions& o = args->options;
  CLI::App* command = app.add_subcommand(
      "sample", "Write the built-in synthetic stereo sequence (KITTI raw layout, known depth)");
  command->add_option("--out", args->out_dir, "root folder to write (a KITTI raw root)")
      ->required();
  command->add_option("--split", args->split_path,
                      "also write its split list here (default: <out>/split.txt)");
  command->add_option("--frames", o.num_frames, "number of frames")->capture_default_str();
  command->add_option("--seed", o.seed, "scene seed")->capture_default_str();
  command->add_option("--drive", o.drive, "drive number in the sequence name")
      ->capture_default_str();
  command->add_option("--width", o.width, "image width")->capture_default_str();
  command->add_option("--height", o.height, "image height")->capture_default_str();
  AddOverwriteOption(command, &args->overwrite);
  command->callback([args, status] {
    namespace fs = std::filesystem;
    const std::string split_path = args->split_path.empty()
                                       ? (fs::path(args->out_dir) / "split.txt").string()
                                       : args->split_path;
    // --out is sample's folder (its marker); a split list elsewhere is plain text, kept when it
    // exists unless --overwrite.
    OutputRule split_rule;
    split_rule.job = JobIdentity("sample", "");
    ClaimOutputFolder(args->out_dir, split_rule.job, args->overwrite);
    FileSet out_folder;
    out_folder.Add(args->out_dir, "sample's folder");
    const fs::path split_folder = fs::path(split_path).parent_path();
    split_rule.overwrite =
        args->overwrite ||
        out_folder.Find(split_folder.empty() ? "." : split_folder.string()) != nullptr;
    CheckOutputTarget(split_path, split_rule);
    const std::vector<ImageId> images = WriteSyntheticSequence(args->out_dir, args->options);
    WriteSplitList(split_path, images, split_rule);
    fmt::print("sample: {} frames of {} under {}, split list {}\n", args->options.num_frames,
               SyntheticSequenceName(args->options), args->out_dir, split_path);
    *status = kExitOk;
  });
}

}  // namespace depth_hints::cli
