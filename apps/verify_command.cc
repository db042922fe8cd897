#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "commands.h"
#include "util/progress.h"
#include "store/store_verify.h"

namespace depth_hints::cli {
namespace {

struct VerifyArgs {
  std::string store;
  std::string split;
  bool quiet = false;
};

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

  size_t problems = 0;
  for (const StoreFinding& finding : result.findings) {
    fmt::print("{}: {}\n", finding.image.empty() ? result.path : finding.image, finding.message);
    problems += finding.health != StoreHealth::kSomeFailed;
  }
  for (const std::string& note : result.notes) fmt::print("note: {}\n", note);
  const StoreHealth health = result.health();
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
  command->callback([args, status] { *status = Run(*args); });
}

}  // namespace depth_hints::cli
