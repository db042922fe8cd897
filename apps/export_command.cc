#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "dataset/input_text.h"
#include "store/hint_export.h"
#include "store/hint_store_reader.h"

namespace depth_hints::cli {
namespace {

// Rows without a hint listed in the text output; --json lists all.
constexpr size_t kListedWithoutHint = 20;

}  // namespace

void AddExportCommand(CLI::App& app, int* status) {
  struct Args {
    std::string format = "npy";
    std::string store;
    std::string out_dir;
    bool json = false;
    bool overwrite = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "export",
      "Write a store out in the reference's layout, for its Python trainer (npy) or as KITTI "
      "disparity PNGs (png16); exit 3 when some images of the store have no hint, each counted "
      "and the first 20 named");
  AddChoiceOption<ExportFormat>(command, "--format", &args->format, "what each image becomes")
      ->capture_default_str();
  command->add_option("STORE", args->store, "hint store (.h5)")->required();
  command
      ->add_option("OUT_DIR", args->out_dir,
                   "folder for <sequence>/image_0X/<frame>.npy (or .png and .json)")
      ->required();
  command->add_flag("--json", args->json,
                    "print the result as JSON, with every image that has no hint");
  AddOverwriteOption(command, &args->overwrite);
  command->callback([args, status] {
    const HintStoreReader store(args->store);
    const HintExport exported =
        ExportHints(store, args->out_dir, RequireValueNamed<ExportFormat>(args->format, "--format"),
                    args->overwrite);
    size_t failed = 0;
    for (const size_t row : exported.without_hint) {
      failed += store.record(row).status == ImageStatus::kFailed;
    }
    const size_t pending = exported.without_hint.size() - failed;
    if (args->json) {
      nlohmann::ordered_json json;
      json["store"] = args->store;
      json["out_dir"] = args->out_dir;
      json["written"] = exported.written;
      json["without_hint"] = exported.without_hint.size();
      json["failed"] = failed;
      json["pending"] = pending;
      json["images_without_hint"] = nlohmann::json::array();
      for (const size_t row : exported.without_hint) {
        const ImageRecord& record = store.record(row);
        json["images_without_hint"].push_back({{"row", row},
                                               {"image", EscapeText(SplitLineText(record.id))},
                                               {"status", StatusName(record.status)},
                                               {"error", EscapeText(record.error)}});
      }
      fmt::print("{}\n", json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    } else {
      fmt::print("export: {} hints written under {}\n", exported.written, args->out_dir);
      if (!exported.without_hint.empty()) {
        fmt::print("export: {} of {} images have no hint, so no file ({} failed, {} pending):\n",
                   exported.without_hint.size(), store.size(), failed, pending);
        for (size_t i = 0; i < std::min(kListedWithoutHint, exported.without_hint.size()); ++i) {
          const ImageRecord& record = store.record(exported.without_hint[i]);
          fmt::print("  {}: {}{}\n", ShortText(SplitLineText(record.id)), StatusName(record.status),
                     record.error.empty() ? "" : ": " + ShortText(record.error, 500));
        }
        if (exported.without_hint.size() > kListedWithoutHint) {
          fmt::print("  ... and {} more (all listed by --json)\n",
                     exported.without_hint.size() - kListedWithoutHint);
        }
      }
    }
    *status = exported.without_hint.empty() ? kExitOk : kExitSomeFailed;
  });
}

}  // namespace depth_hints::cli
