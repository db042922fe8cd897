#include "pipeline/stop_signals.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>

namespace depth_hints {
namespace {

constexpr int kStopSignals[] = {SIGTERM, SIGINT, SIGHUP, SIGUSR1};

std::atomic<int> stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "set from a signal handler");
std::atomic<bool> installed{false};
struct sigaction previous[std::size(kStopSignals)];

// What the handlers print, prepared outside them: the handlers only copy bytes and write(2).
std::string note_label, note_things;
const std::atomic<int>* note_in_flight = nullptr;

// Appends `text` to buffer[*used..capacity), async-signal-safe.
void Append(char* buffer, size_t capacity, size_t* used, const char* text) {
  while (*text != '\0' && *used < capacity) buffer[(*used)++] = *text++;
}

void AppendNumber(char* buffer, size_t capacity, size_t* used, int value) {
  char digits[16];
  size_t count = 0;
  unsigned magnitude = value < 0 ? 0u : static_cast<unsigned>(value);
  do {
    digits[count++] = static_cast<char>('0' + magnitude % 10);
    magnitude /= 10;
  } while (magnitude != 0 && count < sizeof(digits));
  while (count > 0 && *used < capacity) buffer[(*used)++] = digits[--count];
}

const char* ShortSignalName(int signal_number) {
  switch (signal_number) {
    case SIGTERM:
      return "SIGTERM";
    case SIGINT:
      return "SIGINT";
    case SIGHUP:
      return "SIGHUP";
    case SIGUSR1:
      return "SIGUSR1";
    default:
      return "a stop signal";
  }
}

void WriteAll(const char* buffer, size_t size) {
  while (size > 0) {
    const ssize_t written = write(STDERR_FILENO, buffer, size);
    if (written <= 0) return;
    buffer += written;
    size -= static_cast<size_t>(written);
  }
}

void OnStopSignal(int signal_number) {
  // The instance that asked to stop is gone, so the process is on its way out: end it as a stop.
  if (!installed.load()) _exit(kStoppedExitStatus);
  const int saved_errno = errno;
  int none = 0;
  const bool first = stop_signal.compare_exchange_strong(none, signal_number);
  if (note_label.empty() && first) {
    errno = saved_errno;
    return;
  }
  char line[512];
  size_t used = 0;
  Append(line, sizeof(line), &used, "\n");
  Append(line, sizeof(line), &used, note_label.empty() ? "depth-hints" : note_label.c_str());
  Append(line, sizeof(line), &used, ": ");
  Append(line, sizeof(line), &used, ShortSignalName(signal_number));
  if (first) {
    Append(line, sizeof(line), &used, ": stopping after the ");
    if (note_in_flight != nullptr) {
      AppendNumber(line, sizeof(line), &used, note_in_flight->load());
      Append(line, sizeof(line), &used, " ");
    }
    Append(line, sizeof(line), &used, note_things.c_str());
    Append(line, sizeof(line), &used, " in flight (");
    Append(line, sizeof(line), &used, signal_number == SIGINT ? "Ctrl-C" : "send it");
    Append(line, sizeof(line), &used, " again to stop now)\n");
    WriteAll(line, used);
    errno = saved_errno;
    return;
  }
  Append(line, sizeof(line), &used,
         " again: stopped now; what was finished is kept, run the same command again to "
         "resume\n");
  WriteAll(line, used);
  _exit(kStoppedExitStatus);
}

}  // namespace

ScopedStopSignals::ScopedStopSignals(std::string label, std::string things,
                                     const std::atomic<int>* in_flight) {
  if (installed.exchange(true)) {
    throw std::logic_error("ScopedStopSignals: only one instance may exist at a time");
  }
  stop_signal = 0;
  note_label = std::move(label);
  note_things = std::move(things);
  note_in_flight = in_flight;
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  for (int signal_number : kStopSignals) sigaddset(&action.sa_mask, signal_number);
  action.sa_flags = SA_RESTART;
  for (size_t i = 0; i < std::size(kStopSignals); ++i) {
    sigaction(kStopSignals[i], &action, &previous[i]);
  }
}

ScopedStopSignals::~ScopedStopSignals() {
  note_in_flight = nullptr;
  installed = false;
  // After a stop the handlers stay: a signal during the rest of the exit must still end the
  // process with kStoppedExitStatus, not by the default action (SIGINT's gives status 130).
  if (stop_signal.load() != 0) return;
  for (size_t i = 0; i < std::size(kStopSignals); ++i) {
    sigaction(kStopSignals[i], &previous[i], nullptr);
  }
}

int ScopedStopSignals::StopSignal() { return stop_signal.load(std::memory_order_relaxed); }

std::string SignalName(int signal_number) {
  const char* name = ShortSignalName(signal_number);
  return std::strcmp(name, "a stop signal") == 0 ? fmt::format("signal {}", signal_number) : name;
}

}  // namespace depth_hints
