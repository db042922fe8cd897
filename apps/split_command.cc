#include <fmt/format.h>

#include <memory>

#include "commands.h"
#include "dataset/kitti_layout.h"
#include "dataset/split_list.h"
#include "util/output_file.h"

namespace depth_hints::cli {

void AddSplitCommand(CLI::App& app, int* status) {
  struct Args {
    std::string kitti_root;
    std::string out_path;
    bool overwrite = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "split", "Write a split list of every stereo frame (both sides) of a KITTI raw tree");
  command->add_option("--kitti-root", args->kitti_root, "KITTI raw root")->required();
  command->add_option("--out", args->out_path, "split list to write")
      ->required()
      ->check(InExistingFolder());
  AddOverwriteOption(command, &args->overwrite);
  command->callback([args, status] {
    // A plain text list has no room for its job: an existing file is kept unless --overwrite.
    OutputRule rule;
    rule.job = JobIdentity("split", args->kitti_root);
    rule.overwrite = args->overwrite;
    CheckOutputTarget(args->out_path, rule);
    const std::vector<ImageId> images = ScanKittiRaw(args->kitti_root);
    WriteSplitList(args->out_path, images, rule);
    fmt::print("split: {} images written to {}\n", images.size(), args->out_path);
    *status = kExitOk;
  });
}

}  // namespace depth_hints::cli
