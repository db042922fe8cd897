// Stop signals become a polled request while the handler object lives, and only then.
#include "pipeline/stop_signals.h"

#include <gtest/gtest.h>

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

TEST(ScopedStopSignals, OneAtATime) {
  const ScopedStopSignals stop;
  EXPECT_THROW(ScopedStopSignals(), std::logic_error);
}

}  // namespace
}  // namespace depth_hints
