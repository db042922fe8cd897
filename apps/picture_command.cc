#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "commands.h"
#include "dataset/calibration.h"
#include "dataset/split_list.h"
#include "eval/ground_truth_error.h"
#include "eval/hint_error_map.h"
#include "image/image_io.h"
#include "report/base_image.h"
#include "report/hint_picture.h"
#include "store/hint_store_reader.h"
#include "util/output_file.h"

namespace depth_hints::cli {
namespace {

struct PictureArgs {
  std::string store;
  std::string image;  // split-line form; empty: the first image with a hint
  std::string out_path;
  std::string kitti_root;  // empty: the store's source root
  std::string units = "disparity";
  std::string range;  // "LOW:HIGH"; empty: automatic
  std::string colour_map = "magma";
  std::string no_hint_colour = "black";
  bool no_title = false, no_truth = false, overwrite = false;
  std::string compare;  // another store of the same hint size; empty: none
};

// The row of `args.image` in `store`, or of its first image with a hint; throws unless it is done.
size_t ChosenRow(const HintStoreReader& store, const std::string& image) {
  std::optional<size_t> row;
  if (image.empty()) {
    for (size_t i = 0; i < store.size() && !row; ++i) {
      if (store.record(i).status == ImageStatus::kDone) row = i;
    }
    if (!row) throw std::runtime_error(fmt::format("{} holds no hint", store.path()));
  } else {
    const SplitLine line = ParseSplitLine(image, 1);
    if (!line.id) throw CLI::ValidationError(line.error);
    row = store.Find(*line.id);
    if (!row) throw std::runtime_error(fmt::format("{} does not list {}", store.path(), image));
  }
  const ImageRecord& record = store.record(*row);
  if (record.status != ImageStatus::kDone) {
    throw std::runtime_error(fmt::format("{}: {} has no hint (its status is {})", store.path(),
                                         ToString(record.id), StatusName(record.status)));
  }
  return *row;
}

// The hint of `row` in `units`, and the label of those units.
std::pair<cv::Mat, std::string> HintValues(const HintStoreReader& store, size_t row,
                                           MapUnits units) {
  const HintCamera& camera = store.camera();
  if (units == MapUnits::kDisparity) {
    return {store.ReadDisparity(row), fmt::format("px at {}x{}", camera.width, camera.height)};
  }
  const bool metric = store.record(row).calibration.has_value();
  const cv::Mat depth = metric ? store.ReadMetricDepth(row) : store.ReadDepth(row);
  const std::string unit = metric ? "m" : "camera units";
  if (units == MapUnits::kDepth) return {depth, unit};
  cv::Mat inverse;
  cv::divide(1.0, depth, inverse);  // 0 where the depth is 0
  return {inverse, "1/" + unit};
}

// "LOW:HIGH" as a colour scale, or the automatic scale of `values`.
ColourScale ScaleOf(const PictureArgs& args, MapUnits units, const cv::Mat& values) {
  if (args.range.empty()) return AutomaticScale(values, units, args.colour_map);
  float low = 0, high = 0;
  char rest = 0;
  if (std::sscanf(args.range.c_str(), "%f:%f%c", &low, &high, &rest) != 2 || !(high > low) ||
      low < 0) {
    throw CLI::ValidationError(
        "--range", fmt::format("'{}' is not LOW:HIGH with 0 <= LOW < HIGH", args.range));
  }
  return {units, low, high, args.colour_map};
}

struct Picture {
  cv::Mat image;
  std::string what;  // the image drawn and its input file, for the command's line
};

// Adds the files it reads besides the stores to `inputs`.
Picture DrawPicture(const PictureArgs& args, FileSet& inputs) {
  const HintStoreReader store(args.store);
  const size_t row = ChosenRow(store, args.image);
  const ImageRecord& record = store.record(row);
  const MapUnits units = *FindMapUnits(args.units);
  BaseImageFinder finder(store, args.kitti_root);
  const BaseImage input = finder.Find(row);
  if (!input.path) throw std::runtime_error(input.error);
  inputs.Add(*input.path, "the input image");

  auto [values, unit_label] = HintValues(store, row, units);
  std::vector<PicturePanel> panels = {{"hint of " + args.store, values}};
  std::string title = fmt::format("{} (row {} of {})", ToString(record.id), row, args.store);
  if (!args.compare.empty()) {
    const HintStoreReader other(args.compare);
    if (other.camera().width != store.camera().width ||
        other.camera().height != store.camera().height) {
      throw std::runtime_error(
          fmt::format("{} holds hints of another size than {}", args.compare, args.store));
    }
    const size_t other_row = ChosenRow(other, ToString(record.id));
    panels.push_back({"hint of " + args.compare, HintValues(other, other_row, units).first});
    title = fmt::format("{}: {} above, {} below", ToString(record.id), args.store, args.compare);
  }
  // --no-hint-colour was checked when parsed.
  const HintPictureStyle style{ScaleOf(args, units, values), unit_label, !args.no_title,
                               ParseNoValueColour(args.no_hint_colour).value()};

  std::optional<HintErrorMap> truth;
  if (!args.no_truth) {
    const std::string root = args.kitti_root.empty() ? store.source_root() : args.kitti_root;
    try {
      truth = HintErrorAgainstTruth(
          store, row, LayoutOfListing(store.split_path()).value_or(StereoLayout::kKittiRaw), root);
    } catch (const GroundTruthError& error) {
      std::cerr << "picture: no ground-truth overlay: " << error.what() << "\n";
    } catch (const CalibrationError& error) {
      std::cerr << "picture: no ground-truth overlay: " << error.what() << "\n";
    }
  }
  const std::optional<TruthOverlay> overlay =
      truth
          ? std::optional(TruthOverlay{
                truth->caption + (args.compare.empty() ? "" : " (the hint of " + args.store + ")"),
                truth->error, truth->top, truth->units})
          : std::nullopt;
  return {
      HintPicture(title, ReadRgbImage(*input.path), panels, style, overlay ? &*overlay : nullptr),
      fmt::format("{} ({}){}", ToString(record.id), *input.path,
                  overlay ? ", with its error at the ground truth's points" : "")};
}

}  // namespace

void AddPictureCommand(CLI::App& app, int* status) {
  auto args = std::make_shared<PictureArgs>();
  CLI::App* command = app.add_subcommand(
      "picture",
      "Draw one image of a store (any layout): a title, the input image, its colour-mapped hint "
      "with its coverage and a colour bar, and where the image has ground truth (LiDAR, "
      "disparity) the hint's error at the truth's points");
  command->add_option("STORE", args->store, "hint store (.h5)")->required();
  command->add_option("--image", args->image,
                      "'<sequence> <frame> <l|r>' (default: the first image with a hint)");
  command->add_option("--out", args->out_path, "PNG to write")
      ->required()
      ->check(InExistingFolder());
  command->add_option("--kitti-root,--root", args->kitti_root,
                      "where the input images and the ground truth are (default: the store's "
                      "source root)");
  std::vector<std::string> unit_names;
  std::string units_help = "what the colours show:";
  for (const MapUnitsInfo& info : MapUnitsList()) {
    unit_names.push_back(info.name);
    units_help += fmt::format(" {} ({});", info.name, info.description);
  }
  units_help.back() = '.';
  command->add_option("--units", args->units, units_help + " Near is bright in all")
      ->check(CLI::IsMember(unit_names))
      ->capture_default_str();
  command->add_option("--range", args->range,
                      "LOW:HIGH in the units, the same for every picture (default: 0 to the 99th "
                      "percentile of the image's values; depth: 1st to 99th)");
  command->add_option("--colormap", args->colour_map, "colour map")
      ->check(CLI::IsMember(ColourMapNames()))
      ->capture_default_str();
  command
      ->add_option("--no-hint-colour", args->no_hint_colour,
                   "colour of the pixels without a hint: black, white, gray or #rrggbb (the far "
                   "end of magma and inferno is nearly black)")
      ->check([](const std::string& text) -> std::string {
        return ParseNoValueColour(text) ? "" : "not black, white, gray or #rrggbb";
      })
      ->capture_default_str();
  command->add_flag("--no-title", args->no_title, "no title line (for a figure with a caption)");
  command->add_flag("--no-truth", args->no_truth, "no ground-truth error overlay");
  command->add_option("--compare", args->compare,
                      "another store of the same hint size: its hint of the image is drawn below, "
                      "on the same colour scale");
  AddOverwriteOption(command, &args->overwrite);
  command->callback([args, status] {
    // The PNG records this job (its tEXt chunk): a picture of the same store is replaced.
    FileSet inputs;
    inputs.Add(args->store, "the store");
    inputs.Add(args->compare, "the compared store");
    OutputRule rule;
    rule.job = JobIdentity("picture", args->store);
    rule.overwrite = args->overwrite;
    rule.inputs = &inputs;
    rule = WithPngIdentity(rule);
    CheckOutputTarget(args->out_path, rule);
    const Picture picture = DrawPicture(*args, inputs);
    CheckOutputTarget(args->out_path, rule);
    WritePng(args->out_path, picture.image, rule);
    fmt::print("picture: {} -> {}\n", picture.what, args->out_path);
    *status = kExitOk;
  });
}

}  // namespace depth_hints::cli
