#include <fmt/format.h>

#include <memory>

#include "commands.h"
#include "dataset/kitti_layout.h"
#include "dataset/split_list.h"
#include "dataset/stereo_manifest.h"
#include "util/output_file.h"

namespace depth_hints::cli {
namespace {

// Writes the lines of the split list `split_path` that generate could make from `kitti_root` with
// `extension` (their pair there and readable) to `out_path`, and says how many were kept and
// dropped.
void WritePresentLines(const std::string& kitti_root, const std::string& split_path,
                       ImageExtension extension, const std::string& out_path,
                       const OutputRule& rule) {
  const SplitList split = ReadSplitList(split_path);
  const StereoManifest manifest = KittiRawManifest(kitti_root, split, extension);
  std::string text;
  size_t kept = 0;
  for (const ManifestLine& line : manifest.lines) {
    if (!line.good()) continue;
    text += line.text + '\n';
    ++kept;
  }
  WriteOutputFile(out_path, text, rule);
  fmt::print(
      "split: {} of the {} lines of {} kept (their images are under {}), {} dropped; "
      "written to {}\n",
      kept, manifest.lines.size(), split_path, kitti_root, manifest.lines.size() - kept, out_path);
}

}  // namespace

void AddSplitCommand(CLI::App& app, int* status) {
  struct Args {
    std::string kitti_root;
    std::string out_path;
    std::string intersect_path;
    std::string image_ext = "auto";
    bool overwrite = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "split",
      "Write a split list of every stereo frame (both sides) of a KITTI raw tree, or (--intersect) "
      "the lines of a split list whose images it holds");
  command->add_option("--kitti-root", args->kitti_root, "KITTI raw root")->required();
  CLI::Option* intersect =
      command->add_option("--intersect", args->intersect_path,
                          "write only the lines of this split list whose images are there (and "
                          "readable) under --kitti-root: the same text, in its order");
  AddChoiceOption<ImageExtension>(command, "--image-ext", &args->image_ext,
                                  "with --intersect, which images count, as generate's --image-ext")
      ->capture_default_str()
      ->needs(intersect);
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
    if (!args->intersect_path.empty()) {
      WritePresentLines(args->kitti_root, args->intersect_path,
                        RequireValueNamed<ImageExtension>(args->image_ext, "--image-ext"),
                        args->out_path, rule);
      *status = kExitOk;
      return;
    }
    const std::vector<ImageId> images = ScanKittiRaw(args->kitti_root);
    WriteSplitList(args->out_path, images, rule);
    fmt::print("split: {} images written to {}\n", images.size(), args->out_path);
    *status = kExitOk;
  });
}

}  // namespace depth_hints::cli
