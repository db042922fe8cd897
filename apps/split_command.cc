#include <fmt/format.h>

#include <memory>

#include "commands.h"
#include "dataset/kitti_layout.h"
#include "dataset/split_list.h"

namespace depth_hints::cli {

void AddSplitCommand(CLI::App& app, int* status) {
  struct Args {
    std::string kitti_root;
    std::string out_path;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "split", "Write a split list of every stereo frame (both sides) of a KITTI raw tree");
  command->add_option("--kitti-root", args->kitti_root, "KITTI raw root")->required();
  command->add_option("--out", args->out_path, "split list to write")
      ->required()
      ->check(InExistingFolder());
  command->callback([args, status] {
    const std::vector<ImageId> images = ScanKittiRaw(args->kitti_root);
    WriteSplitList(args->out_path, images);
    fmt::print("split: {} images written to {}\n", images.size(), args->out_path);
    *status = kExitOk;
  });
}

}  // namespace depth_hints::cli
