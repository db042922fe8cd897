// Turns SIGTERM, SIGINT, SIGHUP and SIGUSR1 (what Slurm sends before a time limit with --signal)
// into a request to stop that a long job polls, while an instance lives; the previous handlers
// come back when it goes, unless a stop was asked (then any later such signal ends the process
// at once with kStoppedExitStatus, as the process is ending anyway). The first such signal is acknowledged on stderr at once; a second one
// ends the process at once with kStoppedExitStatus (nothing is lost that a re-run cannot
// resume: finished work is journaled as it comes).
#pragma once

#include <atomic>
#include <string>

namespace depth_hints {

// The exit status of a run stopped by a signal, cleanly or at once: sysexits.h's EX_TEMPFAIL
// ("try again later"), as running the same command again resumes.
constexpr int kStoppedExitStatus = 75;

class ScopedStopSignals {
 public:
  // Installs the handlers; only one instance may exist at a time (std::logic_error otherwise).
  // On the first signal, stderr gets "<label>: SIGINT: stopping after the N <things> in flight
  // (Ctrl-C again to stop now)", N read from `in_flight` at that moment; no line when `label`
  // is empty. `in_flight` must outlive this object.
  explicit ScopedStopSignals(std::string label = {}, std::string things = "images",
                             const std::atomic<int>* in_flight = nullptr);
  ~ScopedStopSignals();
  ScopedStopSignals(const ScopedStopSignals&) = delete;
  ScopedStopSignals& operator=(const ScopedStopSignals&) = delete;

  // The signal that asked to stop, 0 while none has. Cheap; callable from any thread.
  static int StopSignal();
};

// "SIGTERM", "SIGINT", "SIGHUP", "SIGUSR1", else "signal N".
std::string SignalName(int signal_number);

}  // namespace depth_hints
