// depth-hints-train: the commands that need LibTorch (train, predict, evaluate --checkpoint).
// A binary of its own because loading LibTorch takes seconds; `depth-hints` hands these
// commands to it.
#include <malloc.h>

#include "commands.h"

int main(int argc, char** argv) {
  using namespace depth_hints::cli;
  // torch frees and allocates the same large blocks every training step; by default glibc gives
  // them back to the kernel and faults them in again, which doubled the step time. Keep 1 GB of
  // freed memory at the top of the heap instead (as MALLOC_TOP_PAD_=1000000000 would).
  mallopt(M_TOP_PAD, 1 << 30);
  CLI::App app{"depth-hints-train: train and run a monocular depth network on Depth Hints"};
  app.set_version_flag("--version", DEPTH_HINTS_VERSION);
  app.require_subcommand(1);
  app.footer(ExitStatusHelp());
  int status = kExitOk;
  AddTrainCommand(app, &status);
  AddPredictCommand(app, &status);
  AddEvaluateCommand(app, &status);
  return RunCommandLine(app, argc, argv, status);
}
