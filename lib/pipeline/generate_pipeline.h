// `generate`: the hints of every image of a split list, a stereo manifest or a layout (or of one
// shard of them) into one store, in parallel (TBB pipeline read+match+fuse+encode -> journal)
// with a bounded number of images in flight. Crash-safe and resumable: finished images go to
// <store>.journal (see hint_journal.h) as they come; the store is assembled from the journal at
// the end, written as <store>.partial and renamed to <store> once complete. Re-running the same
// command after a kill, a stop signal or an I/O error skips the journaled images; the store it
// makes equals, image by image, that of an uninterrupted run. Failed images are tried again on
// each run that resumes; a store already complete for the same job is kept as it is (unless
// `restart`).
#pragma once

#include <atomic>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dataset/kitti_layout.h"
#include "dataset/stereo_manifest.h"
#include "fusion/fusion.h"
#include "pipeline/shard.h"
#include "stereo/sgbm_sweep.h"
#include "stereo/sweep_config.h"
#include "store/hint_encoding.h"

namespace depth_hints {

// Which images of a stereo pair get a hint.
enum class SideChoice { kLeft, kRight, kBoth };

// The images come from exactly one of: a KITTI raw tree and a split list (kitti_root and
// split_path), a CSV manifest (manifest_path), or a layout scanned under layout_root
// (kitti-2015, middlebury-2014). Bad manifest lines become failed rows, as bad split lines do.
struct GenerateOptions {
  std::string kitti_root;
  std::string split_path;
  std::string manifest_path;
  std::optional<StereoLayout> layout;  // scanned layouts only: kitti-raw is kitti_root + split
  std::string layout_root;
  SideChoice sides = SideChoice::kBoth;  // of each pair of a manifest or scanned layout
  ImageExtension image_extension = ImageExtension::kAuto;  // kitti-raw: which files to read
  std::string out_path;        // the store (for a shard: see ShardStorePath)
  std::optional<Shard> shard;  // set: make only this shard of the split list
  bool restart = false;        // make everything again: no resuming, no keeping the store
  bool overwrite = false;      // replace a summary JSON at the store's that generate did not write
  // Make the failed rows of a complete store of this job again, keeping its done rows (a
  // journal of the job is resumed as always: its failed rows are made again anyway).
  bool retry_failed = false;
  cv::Size hint_size{1024, 320};
  // Hints at the images' own size instead of hint_size: that of the first pair, which every
  // image must have (an image of another size fails, naming both sizes).
  bool native_size = false;
  SweepConfig sweep = SweepConfig::Reference();
  FusionOptions fusion;  // the hole rule, and whether the store keeps the confidence
  // --extra-candidates: a folder of one more candidate per image (pipeline/extra_candidate.h);
  // empty: the sweep's candidates alone.
  std::string extra_candidates;
  MatcherKind matcher = kDefaultMatcher;  // both give the same bits; native is faster
  // Scale the sweep's disparity counts by hint width / 1024 (the width the reference sweep is
  // made for), rounded to multiples of 16; for a sweep that was not given explicitly.
  bool scale_sweep = false;
  int threads = 0;          // 0: all cores
  int pairs_in_flight = 0;  // stereo pairs in memory at once; 0: 2 per thread
  int deflate_level = kDefaultDeflateLevel;
  StoreCodec codec = StoreCodec::kDeflate;  // how the store's chunks are compressed
  std::string tool_version;
};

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
  // The first kListedFailures failed images (images_failed counts them all; the store's index
  // holds every one), so that a job of a million bad lines keeps a small summary.
  std::vector<ImageFailure> failures;
};
inline constexpr size_t kListedFailures = 1000;

// Counts a failed image in `summary`, listing it while fewer than kListedFailures are.
void AddFailure(GenerateSummary* summary, ImageFailure failure);

// Called once before the first image (done = the images of an earlier run, resumed, and the
// images_unread, which are failed), then
// from the writing thread after each image, in split order but that the second side of a frame
// follows its first (the two are made from one decoded pair).
using ProgressCallback = std::function<void(size_t done, size_t failed, size_t total)>;
// Polled while images are read in: a signal number to stop (see ScopedStopSignals), else 0.
using StopCheck = std::function<int()>;

// Checks every option before reading any image (throws std::invalid_argument or
// std::runtime_error naming the problem), then runs. Failed images are recorded in the store
// and the summary. When `stop` asks to, no more images are started, those in flight finish, the
// journal is synced and the summary says interrupted_by (no store is made). `in_flight`, when
// given, is kept equal to the number of images being computed (for a stop message). An error
// writing the journal or the store stops the run and throws StoreError, saying that a re-run
// resumes. The summary JSON (SummaryPath) is written in every case but an error. A job none
// of whose rows can be made (no image found: a wrong root) throws std::runtime_error at once,
// with CheckInputs' suggested root.
GenerateSummary RunGenerate(const GenerateOptions& options, const ProgressCallback& progress,
                            const StopCheck& stop = {}, std::atomic<int>* in_flight = nullptr);

// What `generate --check` finds: the rows a run would make, from directory listings and image
// headers only (no image is decoded, nothing is written).
struct InputCheck {
  struct Group {
    std::string name;  // a KITTI sequence, or the part of a pair's id before its last '/'
    size_t present = 0, missing = 0;
  };
  std::vector<Group> groups;            // in listing order
  size_t present = 0, missing = 0;      // rows whose images are all there and readable, or not
  std::vector<ImageFailure> problems;   // one per missing row
  std::optional<cv::Size> source_size;  // of the first present image (from its header)
  cv::Size hint_size;                   // what the store would hold
  size_t distinct_runs = 0;             // SGBM runs per image of the sweep
  // When nothing is found under a KITTI root: a folder one level up or down under which the
  // split's first images are.
  std::optional<std::string> suggested_root;
};
// Throws as RunGenerate does for bad options.
InputCheck CheckInputs(const GenerateOptions& options);

// "; the split's images are under ROOT: did you mean --kitti-root ROOT?", or "" without a root.
std::string SuggestedRootText(const std::optional<std::string>& root);

// "<store stem>.summary.json" beside the store.
std::string SummaryPath(const std::string& store_path);

// The summary as a JSON document.
std::string SummaryToJson(const GenerateSummary& summary);

}  // namespace depth_hints
