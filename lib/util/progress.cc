#include "util/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>

namespace depth_hints {

std::string FormatDuration(double seconds) {
  const long total = std::lround(std::max(0.0, seconds));
  if (total >= 3600) return fmt::format("{}h{:02d}m", total / 3600, (total % 3600) / 60);
  if (total >= 60) return fmt::format("{}m{:02d}s", total / 60, total % 60);
  return fmt::format("{}s", total);
}

ProgressReporter::ProgressReporter(std::string label, size_t total, std::FILE* stream,
                                   double log_interval_seconds)
    : label_(std::move(label)),
      total_(total),
      stream_(stream),
      terminal_(isatty(fileno(stream)) == 1),
      interval_seconds_(terminal_ ? 0.2 : log_interval_seconds),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

void ProgressReporter::Update(size_t done, size_t failed) {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_print_).count() < interval_seconds_) return;
  last_print_ = now;
  Print(done, failed, false);
}

void ProgressReporter::Finish(size_t done, size_t failed) { Print(done, failed, true); }

void ProgressReporter::Print(size_t done, size_t failed, bool final) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  const std::string eta =
      rate > 0 ? FormatDuration(static_cast<double>(total_ - std::min(done, total_)) / rate)
               : "?";
  const std::string failures = failed > 0 ? fmt::format(", {} failed", failed) : "";
  if (terminal_) {
    constexpr int kBarWidth = 30;
    const double fraction = total_ > 0 ? static_cast<double>(done) / total_ : 1.0;
    const int filled = static_cast<int>(fraction * kBarWidth);
    fmt::print(stream_, "\r{} [{}{}] {}/{} {:.2f} img/s {} {}{}\x1b[K", label_,
               std::string(filled, '#'), std::string(kBarWidth - filled, '.'), done, total_, rate,
               final ? "took" : "ETA", final ? FormatDuration(elapsed) : eta, failures);
    if (final) fmt::print(stream_, "\n");
  } else {
    fmt::print(stream_, "{}: {}/{} images{}, {:.2f} images/s, {} {}\n", label_, done, total_,
               failures, rate, final ? "took" : "ETA",
               final ? FormatDuration(elapsed) : eta);
  }
  std::fflush(stream_);
}

}  // namespace depth_hints
