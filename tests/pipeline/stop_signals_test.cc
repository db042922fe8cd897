// Stop signals become a polled request while the handler object lives, and only then.
#include "pipeline/stop_signals.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <stdexcept>

namespace depth_hints {
namespace {

TEST(ScopedStopSignals, TurnsEachStopSignalIntoARequest) {
  for (int signal_number : {SIGTERM, SIGINT, SIGHUP, SIGUSR1}) {
    const ScopedStopSignals stop;
    EXPECT_EQ(ScopedStopSignals::StopSignal(), 0);
    std::raise(signal_number);
    EXPECT_EQ(ScopedStopSignals::StopSignal(), signal_number);
  }
  EXPECT_EQ(SignalName(SIGUSR1), "SIGUSR1");
  EXPECT_EQ(SignalName(SIGHUP), "SIGHUP");
  EXPECT_EQ(SignalName(SIGQUIT), "signal 3");
}

TEST(ScopedStopSignals, RestoresThePreviousHandlers) {
  static int seen = 0;
  const auto previous = std::signal(SIGUSR1, [](int) { seen = 1; });
  { const ScopedStopSignals stop; }
  std::raise(SIGUSR1);
  EXPECT_EQ(seen, 1);
  std::signal(SIGUSR1, previous);
}

// A second signal that comes after a stopped job's handlers went (while the process exits) still
// ends it as a stop, with the resumable status, not by the signal's default action.
TEST(ScopedStopSignals, ASignalAfterAStoppedInstanceWentEndsTheProcessAsAStop) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    {
      const ScopedStopSignals stop;
      std::raise(SIGINT);
    }
    std::raise(SIGINT);
    _exit(0);  // not reached
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), kStoppedExitStatus);
}

TEST(ScopedStopSignals, OneAtATime) {
  const ScopedStopSignals stop;
  EXPECT_THROW(ScopedStopSignals(), std::logic_error);
}

}  // namespace
}  // namespace depth_hints
