// Progress of a long job: a redrawn bar with rate and ETA on a terminal, plain log lines at a
// fixed interval otherwise (batch jobs, log files). Rate and ETA count only the items this run
// finishes: items done before it started (a resumed job's) are given as `already_done`. Items are
// images unless named otherwise (the trainer counts steps).
// A ProgressReporter is not thread-safe: report from one thread (generate's writing stage).
#pragma once

#include <chrono>
#include <cstdio>
#include <optional>
#include <string>

namespace depth_hints {

class ProgressReporter {
 public:
  // `label` starts every line; `stream` is usually stderr. A terminal is detected with isatty.
  // The clock starts here. `unit` names the items (plural).
  ProgressReporter(std::string label, size_t total, std::FILE* stream = stderr,
                   double log_interval_seconds = 30.0, size_t already_done = 0,
                   std::string unit = "images");
  // Reports `done` items finished so far (already_done included), `failed` of them failed;
  // `detail`, when not empty, ends the line (e.g. the trainer's epoch and loss). Cheap when
  // nothing is due.
  void Update(size_t done, size_t failed, const std::string& detail = {});
  // Draws the final state and ends the line. `items_per_second`, when given, is the speed
  // shown (a summary's figure for the same run, so that both say the same); else this
  // reporter's own.
  void Finish(size_t done, size_t failed, std::optional<double> items_per_second = {},
              const std::string& detail = {});
  // This run's items per second so far: (done - already_done) / seconds since construction.
  double ItemsPerSecond(size_t done) const;

 private:
  void Print(size_t done, size_t failed, bool final, double rate, const std::string& detail);
  double Elapsed() const;

  std::string label_;
  size_t total_;
  std::FILE* stream_;
  bool terminal_;
  double interval_seconds_;
  size_t already_done_;
  std::string unit_;
  std::chrono::steady_clock::time_point start_, last_print_;
};

// "1h02m", "3m05s", "42s".
std::string FormatDuration(double seconds);

}  // namespace depth_hints
