#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "commands.h"
#include "dataset/split_list.h"
#include "pipeline/evaluation_tables.h"
#include "pipeline/inspection_curves.h"
#include "report/inspection_pictures.h"
#include "report/inspection_report.h"
#include "report/store_inspection.h"
#include "store/hint_store_reader.h"
#include "util/progress.h"

namespace depth_hints::cli {
namespace {

struct InspectArgs {
  std::string store;
  bool json = false;
  bool csv = false;
  std::string pictures_dir;
  size_t worst = 10;
  std::vector<std::string> images;
  std::string kitti_root;
  bool quiet = false;
  bool overwrite = false;
  bool evaluate = false;  // the page also shows evaluate's scores against the ground truth
};

// The rows of the --image lines; throws naming a line that is malformed or not in the store.
std::vector<size_t> ChosenRows(const HintStoreReader& store, const InspectArgs& args) {
  std::vector<size_t> rows;
  for (const std::string& text : args.images) {
    const SplitLine line = ParseSplitLine(text, 1);
    if (!line.id) throw CLI::ValidationError("--image", line.error);
    const std::optional<size_t> row = store.Find(*line.id);
    if (!row)
      throw std::runtime_error(fmt::format("{} does not hold the image '{}'", args.store, text));
    rows.push_back(*row);
  }
  return rows;
}

int Run(const InspectArgs& args) {
  const HintStoreReader store(args.store);
  InspectOptions options;
  options.worst_count = args.worst;
  options.chosen_rows = ChosenRows(store, args);

  std::unique_ptr<ProgressReporter> reporter;
  if (!args.quiet) reporter = std::make_unique<ProgressReporter>("inspect", store.size());
  const StoreInspection inspection =
      InspectStore(store, args.store, options, [&](size_t rows_read, size_t) {
        if (reporter) reporter->Update(rows_read, 0);
      });
  if (reporter) reporter->Finish(store.size(), 0);

  if (args.json) {
    fmt::print("{}", InspectionJson(inspection));
  } else if (args.csv) {
    fmt::print("{}", InspectionCsv(inspection));
  } else {
    fmt::print("{}", InspectionText(inspection));
  }

  if (!args.pictures_dir.empty()) {
    // With --json or --csv, stdout is for the document alone.
    std::FILE* messages = args.json || args.csv ? stderr : stdout;
    for (const ImageScore& chosen : inspection.chosen) {
      if (chosen.status != ImageStatus::kDone) {
        fmt::print(stderr, "inspect: no picture of {}: it has no hint (its status is {})\n",
                   ToString(chosen.id),
                   chosen.status == ImageStatus::kFailed ? "failed" : "pending");
      }
    }
    PictureOptions picture_options;
    picture_options.dir = args.pictures_dir;
    picture_options.overwrite = args.overwrite;
    picture_options.kitti_root = args.kitti_root;
    picture_options.rows = PictureRows(inspection);
    const std::string truth_root = args.kitti_root.empty() ? store.source_root() : args.kitti_root;
    if (store.HasConfidence()) {
      picture_options.confidence_curves = GroundTruthConfidenceCurves(store, truth_root);
    }
    if (args.evaluate) picture_options.evaluation_tables = EvaluationTables(store, truth_root);
    const WrittenPictures written = WriteInspectionPictures(store, inspection, picture_options);
    for (const std::string& warning : written.warnings) {
      fmt::print(stderr, "inspect: warning: {}\n", warning);
    }
    fmt::print(messages, "\npictures: {} PNGs in {}; open {}\n", written.pictures.size(),
               args.pictures_dir, written.index_html);
  }
  return kExitOk;
}

}  // namespace

void AddInspectCommand(CLI::App& app, int* status) {
  auto args = std::make_shared<InspectArgs>();
  CLI::App* command = app.add_subcommand(
      "inspect",
      "Statistics of a hint store: coverage, holes, sweep setting usage, disparity and depth, "
      "per sequence, and the worst images; optionally pictures and an HTML page");
  command->add_option("STORE", args->store, "hint store (.h5)")->required();
  CLI::Option* json = command->add_flag("--json", args->json, "print JSON instead of tables");
  command->add_flag("--csv", args->csv, "print CSV (one row per sequence and 'all') instead")
      ->excludes(json);
  command->add_option("--pictures", args->pictures_dir,
                      "write charts, image sheets and index.html into this folder");
  command->add_option("--worst", args->worst, "how many worst images to list and draw")
      ->capture_default_str()
      ->check(CLI::Range(size_t{0}, size_t{10000}));
  command->add_option("--image", args->images,
                      "an image to score and draw instead of the worst: '<sequence> <frame> "
                      "<l|r>' (repeat for more)");
  command->add_option("--images", args->images)->group("");  // its name before 0.3
  command->add_option("--kitti-root,--root", args->kitti_root,
                      "where the input images and, for the confidence curves, the ground truth "
                      "are (default: the store's source root)");
  command->add_flag("--quiet", args->quiet, "no progress output");
  AddOverwriteOption(command, &args->overwrite);
  command
      ->add_flag("--evaluate", args->evaluate,
                 "with --pictures: the page also shows evaluate's scores of every image against "
                 "its ground truth (LiDAR, or the layout's disparity), as depth-hints evaluate "
                 "prints them")
      ->needs(command->get_option("--pictures"));
  command->callback([args, status] { *status = Run(*args); });
}

}  // namespace depth_hints::cli
