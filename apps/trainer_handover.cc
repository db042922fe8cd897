#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <vector>

#include "commands.h"

namespace depth_hints::cli {

bool IsTrainerCommand(int argc, char** argv) {
  if (argc < 2) return false;
  const std::string_view command = argv[1];
  if (command == "train" || command == "predict") return true;
  if (command != "evaluate") return false;
  for (int i = 2; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--checkpoint" || arg.rfind("--checkpoint=", 0) == 0) return true;
  }
  return false;
}

int HandOverToTrainer(char** argv) {
  std::error_code error;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", error);
  const std::string trainer = (self.parent_path() / "depth-hints-train").string();
  std::vector<char*> args{const_cast<char*>(trainer.c_str())};
  for (char** arg = argv + 1; *arg != nullptr; ++arg) args.push_back(*arg);
  args.push_back(nullptr);
  execv(trainer.c_str(), args.data());
  fmt::print(stderr,
             "depth-hints: error: '{}' needs the trainer, {}: {} (it is built when LibTorch, "
             "Debian's libtorch-dev, is installed, and packaged as depth-hints-train)\n",
             argv[1], trainer, std::strerror(errno));
  return kExitError;
}

void AddTrainerCommandListing(CLI::App& app) {
  app.add_subcommand("train",
                     "Train a monocular depth network (monodepth2-style ResNet-18) with the hints "
                     "(run by depth-hints-train: 'depth-hints train --help' lists its options)");
  app.add_subcommand("predict",
                     "Depth of images from a trained checkpoint (run by depth-hints-train: "
                     "'depth-hints predict --help' lists its options)");
}

}  // namespace depth_hints::cli
