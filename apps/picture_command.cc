#include <fmt/format.h>

#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "commands.h"
#include "dataset/split_list.h"
#include "image/image_io.h"
#include "report/base_image.h"
#include "report/hint_picture.h"
#include "store/hint_store_reader.h"
#include "util/output_file.h"

namespace depth_hints::cli {

void AddPictureCommand(CLI::App& app, int* status) {
  struct Args {
    std::string store;
    std::string image;  // split-line form; empty: the first image with a hint
    std::string out_path;
    std::string kitti_root;  // empty: the store's source root
    bool overwrite = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "picture",
      "Draw one image of a store (any layout): a title, its coverage, the input image and its "
      "colour-mapped hint with a colour bar in px");
  command->add_option("STORE", args->store, "hint store (.h5)")->required();
  command->add_option("--image", args->image,
                      "'<sequence> <frame> <l|r>' (default: the first image with a hint)");
  command->add_option("--out", args->out_path, "PNG to write")
      ->required()
      ->check(InExistingFolder());
  command->add_option("--kitti-root,--root", args->kitti_root,
                      "where the input images are (default: the store's source root)");
  AddOverwriteOption(command, &args->overwrite);
  command->callback([args, status] {
    // The PNG records this job (its tEXt chunk): a picture of the same store is replaced.
    FileSet inputs;
    inputs.Add(args->store, "the store");
    OutputRule rule;
    rule.job = JobIdentity("picture", args->store);
    rule.overwrite = args->overwrite;
    rule.inputs = &inputs;
    rule = WithPngIdentity(rule);
    CheckOutputTarget(args->out_path, rule);
    const HintStoreReader store(args->store);
    std::optional<size_t> row;
    if (args->image.empty()) {
      for (size_t i = 0; i < store.size() && !row; ++i) {
        if (store.record(i).status == ImageStatus::kDone) row = i;
      }
      if (!row) throw std::runtime_error(fmt::format("{} holds no hint", args->store));
    } else {
      const SplitLine line = ParseSplitLine(args->image, 1);
      if (!line.id) throw CLI::ValidationError(line.error);
      row = store.Find(*line.id);
      if (!row)
        throw std::runtime_error(fmt::format("{} does not list {}", args->store, args->image));
    }
    const ImageRecord& record = store.record(*row);
    if (record.status != ImageStatus::kDone) {
      throw std::runtime_error(fmt::format("{}: {} has no hint (its status is {})", args->store,
                                           ToString(record.id), StatusName(record.status)));
    }
    BaseImageFinder finder(store, args->kitti_root);
    const BaseImage input = finder.Find(*row);
    if (!input.path) throw std::runtime_error(input.error);
    inputs.Add(*input.path, "the input image");
    CheckOutputTarget(args->out_path, rule);
    const cv::Size size(store.attributes().camera.width, store.attributes().camera.height);
    const cv::Mat picture =
        HintPicture(fmt::format("{} (row {} of {})", ToString(record.id), *row, args->store),
                    ReadRgbImage(*input.path), store.ReadDisparity(*row), "hint disparity",
                    fmt::format("px at {}x{}", size.width, size.height));
    WritePng(args->out_path, picture, rule);
    fmt::print("picture: {} ({}) -> {}\n", ToString(record.id), *input.path, args->out_path);
    *status = kExitOk;
  });
}

}  // namespace depth_hints::cli
