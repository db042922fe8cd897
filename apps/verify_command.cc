#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "dataset/input_text.h"
#include "util/progress.h"
#include "store/store_verify.h"

namespace depth_hints::cli {
namespace {

struct VerifyArgs {
  std::string store;
  std::string split;
  bool quiet = false;
  bool json = false;
};

// Findings of one kind printed one by one; the rest are counted.
constexpr size_t kListedPerKind = 20;

int ExitStatusOf(StoreHealth health) {
  switch (health) {
    case StoreHealth::kWhole:
      return kExitOk;
    case StoreHealth::kSomeFailed:
      return kExitSomeFailed;
    case StoreHealth::kIncomplete:
      return kExitStoreIncomplete;
    case StoreHealth::kSplitMismatch:
      return kExitSplitMismatch;
    case StoreHealth::kDamaged:
      return kExitStoreDamaged;
  }
  return kExitStoreDamaged;
}

const char* VerdictOf(StoreHealth health) {
  switch (health) {
    case StoreHealth::kWhole:
      return "whole";
    case StoreHealth::kSomeFailed:
      return "whole, but some images failed";
    case StoreHealth::kIncomplete:
      return "INCOMPLETE";
    case StoreHealth::kSplitMismatch:
      return "DOES NOT MATCH THE SPLIT LIST";
    case StoreHealth::kDamaged:
      return "DAMAGED";
  }
  return "DAMAGED";
}

int Run(const VerifyArgs& args) {
  std::unique_ptr<ProgressReporter> reporter;
  const StoreVerification result =
      VerifyStore(args.store, args.split, [&](size_t checked, size_t rows) {
        if (args.quiet) return;
        if (!reporter) reporter = std::make_unique<ProgressReporter>("verify", rows);
        reporter->Update(checked, 0);
      });
  if (reporter) reporter->Finish(result.rows, 0);

  const StoreHealth health = result.health();
  if (args.json) {
    nlohmann::ordered_json json;
    json["store"] = EscapeText(result.path);
    json["verdict"] = VerdictOf(health);
    json["exit_status"] = ExitStatusOf(health);
    json["rows"] = result.rows;
    json["done"] = result.done;
    json["failed"] = result.failed;
    json["pending"] = result.pending;
    json["findings"] = nlohmann::json::array();
    for (const StoreFinding& finding : result.findings) {
      json["findings"].push_back({{"kind", VerdictOf(finding.health)},
                                  {"image", EscapeText(finding.image)},
                                  {"message", EscapeText(finding.message)}});
    }
    json["notes"] = nlohmann::json::array();
    for (const std::string& note : result.notes) json["notes"].push_back(EscapeText(note));
    fmt::print("{}\n", json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    return ExitStatusOf(health);
  }
  // At most kListedPerKind findings of each kind; the rest are counted (--json lists all).
  std::map<StoreHealth, size_t> of_kind;
  size_t problems = 0;
  for (const StoreFinding& finding : result.findings) {
    problems += finding.health != StoreHealth::kSomeFailed;
    if (++of_kind[finding.health] > kListedPerKind) continue;
    fmt::print("{}: {}\n", finding.image.empty() ? result.path : ShortText(finding.image),
               finding.message);
  }
  for (const auto& [kind, count] : of_kind) {
    if (count > kListedPerKind) {
      fmt::print("... and {} more {} (all listed by --json)\n", count - kListedPerKind,
                 kind == StoreHealth::kSomeFailed
                     ? "failed images"
                     : fmt::format("findings of kind {}", VerdictOf(kind)));
    }
  }
  for (const std::string& note : result.notes) fmt::print("note: {}\n", note);
  const std::string counts =
      result.rows > 0
          ? fmt::format("{} images ({} done, {} failed, {} pending)", result.rows, result.done,
                        result.failed, result.pending)
          : std::string(std::filesystem::exists(result.path) ? "its index was not read"
                                                             : "there is no store file yet");
  fmt::print("verify: {}: {}: {}{}\n", result.path, VerdictOf(health), counts,
             problems > 0 ? fmt::format(", {} problem{}", problems, problems == 1 ? "" : "s") : "");
  return ExitStatusOf(health);
}

}  // namespace

void AddVerifyCommand(CLI::App& app, int* status) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* command = app.add_subcommand(
      "verify",
      "Check that a hint store is whole: schema, every image readable, index consistent with the "
      "data; exit 0 only if all is well (3: some images failed, 4: incomplete, 5: damaged, "
      "6: not made from --split)");
  command->add_option("STORE", args->store, "hint store (.h5), or the .partial of one")->required();
  command->add_option("--split", args->split,
                      "split list the store must hold, in the same order and with the same "
                      "SHA-256");
  command->add_flag("--quiet", args->quiet, "no progress output");
  command->add_flag("--json", args->json,
                    "print the result as JSON, every finding listed (the text lists 20 of each "
                    "kind and counts the rest)");
  command->callback([args, status] { *status = Run(*args); });
}

}  // namespace depth_hints::cli
