// The job a `generate` run makes (generate_pipeline.h), planned from its options: its store's
// rows and attributes, the files of each row and where the store, its journal and partial file
// go. For lib/pipeline's generate_*.cc only.
// A Job is built once, then only read: safe to share between the run's threads.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dataset/image_id.h"
#include "pipeline/generate_options.h"
#include "store/hint_store.h"
#include "store/store_attributes.h"
#include "store/store_shard.h"

namespace depth_hints::generate_internal {

// The images of a row's stereo pair; empty for a row that failed before any image was read.
struct PairFiles {
  std::string left, right;
};

// What one run makes: the rows of its store and where its files go.
struct Job {
  StoreAttributes attributes;
  std::vector<ImageRecord> rows;            // of this store: the whole split, or the shard's part
  std::vector<PairFiles> files;             // of each row
  std::vector<bool> other_side_listed;      // of each row: its pair's other side is a row too
  std::optional<ShardPlacement> placement;  // set for a shard store
  // With skip_missing: the listing's lines left out (their images are not there), as written.
  std::vector<std::string> skipped_lines;
  std::string store_path, partial_path, journal_path;
};

// Checks what can be checked before anything is read (throws std::invalid_argument or
// std::runtime_error naming the problem); the sweep against the hint width is checked by PlanJob
// once that width is known.
void ValidateOptions(const GenerateOptions& options);

// Reads the job's listing and plans its rows and attributes; throws for what no row can be made
// with (an empty listing, a sweep too wide, an empty shard, an output that is an input).
Job PlanJob(const GenerateOptions& options);

// With the cross-check, counts the found rows of the job checked or made one-sided.
void CountCrossChecked(const Job& job, GenerateSummary* summary);

// A folder one level above or below `root` under which some of the first rows' images are.
std::optional<std::string> NearbyKittiRoot(const std::string& root,
                                           const std::vector<ImageRecord>& rows,
                                           ImageExtension extension);

// The summary of the store at job.store_path if it is complete and of this very job (same
// attributes and rows), else nullopt.
std::optional<GenerateSummary> CompleteStoreOf(const Job& job);

}  // namespace depth_hints::generate_internal
