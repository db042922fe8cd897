// depth-hints: fused-SGM Depth Hints for self-supervised monocular depth training.
#include "commands.h"
#include "util/memory.h"

int main(int argc, char** argv) {
  using namespace depth_hints::cli;
  if (IsTrainerCommand(argc, argv)) return HandOverToTrainer(argv);
  depth_hints::ReuseFreedMemory();
  CLI::App app{"depth-hints: fused-SGM Depth Hints (Watson et al., ICCV 2019) for stereo corpora"};
  app.set_version_flag("--version", DEPTH_HINTS_VERSION);
  app.require_subcommand(1);
  app.footer(ExitStatusHelp());
  int status = kExitOk;
  AddGenerateCommand(app, &status);
  AddExportCommand(app, &status);
  AddPictureCommand(app, &status);
  AddEvaluateCommand(app, &status);
  AddInspectCommand(app, &status);
  AddVerifyCommand(app, &status);
  AddBenchCommand(app, &status);
  AddSampleCommand(app, &status);
  AddSplitCommand(app, &status);
  AddMergeCommand(app, &status);
  AddTrainerCommandListing(app);
  return RunCommandLine(app, argc, argv, status);
}
