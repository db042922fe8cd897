#include "util/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace depth_hints {

std::string FormatDuration(double seconds) {
  const long total = std::lround(std::max(0.0, seconds));
  if (total >= 3600) return fmt::format("{}h{:02d}m", total / 3600, (total % 3600) / 60);
  if (total >= 60) return fmt::format("{}m{:02d}s", total / 60, total % 60);
  return fmt::format("{}s", total);
}

ProgressReporter::ProgressReporter(std::string label, size_t total, std::FILE* stream,
                                   double log_interval_seconds, size_t already_done,
                                   std::string unit)
    : label_(std::move(label)),
      total_(total),
      stream_(stream),
      terminal_(isatty(fileno(stream)) == 1),
      interval_seconds_(terminal_ ? 0.2 : log_interval_seconds),
      already_done_(already_done),
      unit_(std::move(unit)),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

double ProgressReporter::Elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double ProgressReporter::ItemsPerSecond(size_t done) const {
  const double elapsed = Elapsed();
  const size_t made = done > already_done_ ? done - already_done_ : 0;
  return elapsed > 0 ? static_cast<double>(made) / elapsed : 0.0;
}

void ProgressReporter::Update(size_t done, size_t failed, const std::string& detail) {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_print_).count() < interval_seconds_) return;
  last_print_ = now;
  Print(done, failed, false, ItemsPerSecond(done), detail);
}

void ProgressReporter::Finish(size_t done, size_t failed, std::optional<double> items_per_second,
                              const std::string& detail) {
  Print(done, failed, true, items_per_second.value_or(ItemsPerSecond(done)), detail);
}

void ProgressReporter::Print(size_t done, size_t failed, bool final, double rate,
                             const std::string& detail) {
  const double elapsed = Elapsed();
  // No ETA before this run has finished an item: a guess from nothing is worse than none.
  const std::string eta =
      rate > 0 && done > already_done_
          ? FormatDuration(static_cast<double>(total_ - std::min(done, total_)) / rate)
          : "?";
  const std::string failures = failed > 0 ? fmt::format(", {} failed", failed) : "";
  const std::string resumed =
      already_done_ > 0 ? fmt::format(" ({} from before)", already_done_) : "";
  const std::string details = detail.empty() ? "" : ", " + detail;
  if (terminal_) {
    constexpr int kBarWidth = 30;
    const double fraction = total_ > 0 ? static_cast<double>(done) / total_ : 1.0;
    const int filled = static_cast<int>(std::min(1.0, fraction) * kBarWidth);
    fmt::print(stream_, "\r{} [{}{}] {}/{}{} {:.2f} {}/s {} {}{}{}\x1b[K", label_,
               std::string(filled, '#'), std::string(kBarWidth - filled, '.'), done, total_,
               resumed, rate, unit_, final ? "took" : "ETA", final ? FormatDuration(elapsed) : eta,
               failures, details);
    if (final) fmt::print(stream_, "\n");
  } else {
    fmt::print(stream_, "{}: {}/{} {}{}{}, {:.2f} {}/s, {} {}{}\n", label_, done, total_, unit_,
               resumed, failures, rate, unit_, final ? "took" : "ETA",
               final ? FormatDuration(elapsed) : eta, details);
  }
  std::fflush(stream_);
}

}  // namespace depth_hints
