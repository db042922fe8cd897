// What a `generate` run did (generate_pipeline.h): its counts, times, sizes and failures, and
// the summary JSON written beside its store. Used by the run's writing thread only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/shard.h"
#include "util/output_file.h"

namespace depth_hints {

struct ImageFailure {
  std::string image;   // split-line text
  std::string reason;  // one sentence naming the file and the problem
};

// Seconds summed over all threads, per step.
struct StageSeconds {
  double read = 0, match = 0, fuse = 0, encode = 0, write = 0;
};

struct GenerateSummary {
  std::string store_path;  // the store made (or, when interrupted, to be made)
  std::string journal_path;
  std::optional<Shard> shard;
  size_t images_total = 0, images_done = 0, images_failed = 0;
  size_t images_resumed = 0;  // of images_done, those taken from the journal of a run before
  // Of images_failed, rows failed without any work: images missing or unreadable, bad lines.
  size_t images_unread = 0;
  int interrupted_by = 0;     // the stop signal that ended the run early; 0: it completed
  bool was_complete = false;  // the store was already complete for this job: kept as it is
  // With was_complete: failed rows of the store whose images are there now (--retry-failed).
  size_t failed_now_makeable = 0;
  // With skip_missing: lines of the listing left out because their images are not there, and
  // the file that lists them (SkippedListPath); 0 and empty otherwise.
  size_t lines_skipped = 0;
  std::string skipped_list_path;
  double mean_coverage = 0;  // over done images
  double wall_seconds = 0;   // of the whole command: planning, images, assembling the store
  double run_seconds = 0;    // from the first image this run started to the last it wrote
  // Images this run finished (made or failed; not those resumed nor images_unread) /
  // run_seconds: the speed the progress reporter shows too.
  double images_per_second = 0;
  StageSeconds stage_seconds;
  uint64_t store_bytes = 0;
  uint64_t hint_bytes = 0;     // of store_bytes, the done images' hints (the rest: index, metadata)
  double peak_memory_mib = 0;  // peak resident set of the process
  size_t journal_entries_dropped = 0;  // damaged entries of the resumed journal, made again
  // With the cross-check: rows found (not images_unread) whose other side is in the job
  // (checked) or not (made without the check), and the first kListedFailures of the latter.
  size_t images_cross_checked = 0, images_one_sided = 0;
  std::vector<std::string> one_sided;
  // The first kListedFailures failed images (images_failed counts them all; the store's index
  // holds every one), so that a job of a million bad lines keeps a small summary.
  std::vector<ImageFailure> failures;
};
inline constexpr size_t kListedFailures = 1000;

// Counts a failed image in `summary`, listing it while fewer than kListedFailures are.
void AddFailure(GenerateSummary* summary, ImageFailure failure);

// "<store stem>.summary.json" beside the store.
std::string SummaryPath(const std::string& store_path);

// "<store stem>.skipped.txt" beside the store: the lines --skip-missing left out, one per line as
// the listing has them (for a split list, itself a split list).
std::string SkippedListPath(const std::string& store_path);

// Writes `lines` to SkippedListPath. An existing file there is this job's when it holds the same
// lines or the summary beside it says this job made it; throws StoreError when it cannot.
void WriteSkippedList(const std::string& store_path, const std::vector<std::string>& lines,
                      bool overwrite);

// The summary as a JSON document.
std::string SummaryToJson(const GenerateSummary& summary);

// The output rule of the summary JSON: an existing one is this job's when generate wrote it for
// the same store (its "made_by", or the "store" of a summary written before "made_by" was).
OutputRule SummaryRule(const std::string& store_path, bool overwrite);

// Writes the summary JSON whole or not at all (the output rule: a temporary renamed into place);
// throws StoreError when it cannot.
void WriteSummary(const GenerateSummary& summary, bool overwrite);

}  // namespace depth_hints
