// Progress of a long job: a redrawn bar with rate and ETA on a terminal, plain log lines at a
// fixed interval otherwise (batch jobs, log files).
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace depth_hints {

class ProgressReporter {
 public:
  // `label` starts every line; `stream` is usually stderr. A terminal is detected with isatty.
  ProgressReporter(std::string label, size_t total, std::FILE* stream = stderr,
                   double log_interval_seconds = 30.0);
  // Reports `done` items finished so far, `failed` of them failed. Cheap when nothing is due.
  void Update(size_t done, size_t failed);
  // Draws the final state and ends the line.
  void Finish(size_t done, size_t failed);

 private:
  void Print(size_t done, size_t failed, bool final);

  std::string label_;
  size_t total_;
  std::FILE* stream_;
  bool terminal_;
  double interval_seconds_;
  std::chrono::steady_clock::time_point start_, last_print_;
};

// "1h02m", "3m05s", "42s".
std::string FormatDuration(double seconds);

}  // namespace depth_hints
