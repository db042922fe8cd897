// The subcommands of the depth-hints binary. Each Add*Command registers its options on `app`;
// when chosen, the command runs and stores its exit status in *status.
#pragma once

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/stop_signals.h"
#include "util/closed_set.h"

namespace depth_hints::cli {

// Exit statuses shared by all commands.
constexpr int kExitOk = 0;
constexpr int kExitError = 1;       // nothing or not all was done: bad options, I/O error
constexpr int kExitSomeFailed = 3;  // the job ran, but some images failed (listed)
// verify: the store is not whole (worst finding wins; each finding is listed).
constexpr int kExitStoreIncomplete = 4;  // a generate did not finish: .partial/.journal, pending
constexpr int kExitStoreDamaged = 5;     // unreadable, truncated, corrupt, index disagrees
constexpr int kExitSplitMismatch = 6;    // whole, but not made from the given split list
// Stopped by SIGTERM/SIGINT/SIGHUP/SIGUSR1 before the end (cleanly, or at once on a second
// signal); what was done is kept: re-running the same command resumes.
constexpr int kExitInterrupted = kStoppedExitStatus;

void AddGenerateCommand(CLI::App& app, int* status);
void AddExportCommand(CLI::App& app, int* status);
void AddBenchCommand(CLI::App& app, int* status);
void AddSampleCommand(CLI::App& app, int* status);
void AddSplitCommand(CLI::App& app, int* status);
void AddPictureCommand(CLI::App& app, int* status);
void AddEvaluateCommand(CLI::App& app, int* status);
void AddInspectCommand(CLI::App& app, int* status);
void AddVerifyCommand(CLI::App& app, int* status);
void AddMergeCommand(CLI::App& app, int* status);
// Built only with the trainer (DEPTH_HINTS_WITH_TRAINER).
// train, predict and evaluate --checkpoint run in the depth-hints-train binary (LibTorch).
bool IsTrainerCommand(int argc, char** argv);
// Executes depth-hints-train beside this binary with the same arguments; returns only on failure.
int HandOverToTrainer(char** argv);
// Lists train and predict in depth-hints' help (and for its did-you-mean); IsTrainerCommand
// hands them over before parsing, so these entries are never run.
void AddTrainerCommandListing(CLI::App& app);

void AddTrainCommand(CLI::App& app, int* status);
void AddPredictCommand(CLI::App& app, int* status);
// `evaluate STORE --checkpoint CKPT`: the network's depth on the store's images, scored.
struct CheckpointEvaluationArgs {
  std::string store, checkpoint, kitti_root;
  bool synthetic_truth = false, median_scaling = false, post_process = false;
  bool no_crop = false, json = false, csv = false, quiet = false;
};
int EvaluateCheckpoint(const CheckpointEvaluationArgs& args);

// Parses the command line into `app` and runs the chosen command: its status, 0 for --help and
// --version, or kExitError with one message for any other error (a bad command line too: the
// message names the likely intended command or option for a misspelt one).
int RunCommandLine(CLI::App& app, int argc, char** argv, const int& status);

// The nearest of `names` to `word` by edit distance, if close enough to be a typo of it.
std::optional<std::string> NearestName(const std::string& word,
                                       const std::vector<std::string>& names);
// The exit statuses, for the top-level help.
std::string ExitStatusHelp();
// For counts where 0 means a default (threads: all cores): a whole number >= 0.
CLI::Validator CountOrZero(const std::string& zero_means);
// For options naming a file to write: its folder must exist (the message says so).
CLI::Validator InExistingFolder();

// The one --overwrite of every command that writes: replace an existing output this tool did not
// make for the same job (an input of the run is never replaced; docs/bad-input.md).
CLI::Option* AddOverwriteOption(CLI::App* command, bool* overwrite);

// An option taking one name of a closed set (util/closed_set.h): CLI11 accepts only the
// registry's names, and the help ends with each name and its description.
template <typename Enum>
CLI::Option* AddChoiceOption(CLI::App* command, const std::string& flag, std::string* name,
                             std::string help) {
  const char* separator = ": ";
  for (const NamedValue<Enum>& entry : RegistryOf<Enum>()) {
    help += separator + std::string(entry.name) + " " + entry.description;
    separator = "; ";
  }
  return command->add_option(flag, *name, help)->check(CLI::IsMember(NamesOf<Enum>()));
}

// Parses "1024x320"; throws CLI::ValidationError.
cv::Size ParseSize(const std::string& text);

}  // namespace depth_hints::cli
