// `generate`: the hints of every image of a split list, a stereo manifest or a layout (or of one
// shard of them) into one store, in parallel (TBB pipeline read+match+fuse+encode -> journal)
// with a bounded number of images in flight. Crash-safe and resumable: finished images go to
// <store>.journal (see hint_journal.h) as they come; the store is assembled from the journal at
// the end, written as <store>.partial and renamed to <store> once complete. Re-running the same
// command after a kill, a stop signal or an I/O error skips the journaled images; the store it
// makes equals, image by image, that of an uninterrupted run. Failed images are tried again on
// each run that resumes; a store already complete for the same job is kept as it is (unless
// `restart`).
// A second RunGenerate for the same store while one runs is refused (the journal's lock).
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>

#include "pipeline/generate_options.h"
#include "pipeline/generate_summary.h"

namespace depth_hints {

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

}  // namespace depth_hints
