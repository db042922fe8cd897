#include "pipeline/stop_signals.h"

#include <fmt/format.h>

#include <atomic>
#include <csignal>
#include <stdexcept>

namespace depth_hints {
namespace {

constexpr int kStopSignals[] = {SIGTERM, SIGINT, SIGHUP, SIGUSR1};

std::atomic<int> stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "set from a signal handler");
std::atomic<bool> installed{false};
struct sigaction previous[std::size(kStopSignals)];

void OnStopSignal(int signal_number) {
  int none = 0;
  if (!stop_signal.compare_exchange_strong(none, signal_number)) {
    std::signal(signal_number, SIG_DFL);
    std::raise(signal_number);
  }
}

}  // namespace

ScopedStopSignals::ScopedStopSignals() {
  if (installed.exchange(true)) {
    throw std::logic_error("ScopedStopSignals: only one instance may exist at a time");
  }
  stop_signal = 0;
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  for (size_t i = 0; i < std::size(kStopSignals); ++i) {
    sigaction(kStopSignals[i], &action, &previous[i]);
  }
}

ScopedStopSignals::~ScopedStopSignals() {
  for (size_t i = 0; i < std::size(kStopSignals); ++i) {
    sigaction(kStopSignals[i], &previous[i], nullptr);
  }
  installed = false;
}

int ScopedStopSignals::StopSignal() { return stop_signal.load(std::memory_order_relaxed); }

std::string SignalName(int signal_number) {
  switch (signal_number) {
    case SIGTERM:
      return "SIGTERM";
    case SIGINT:
      return "SIGINT";
    case SIGUSR1:
      return "SIGUSR1";
    default:
      return fmt::format("signal {}", signal_number);
  }
}

}  // namespace depth_hints
