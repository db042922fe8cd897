// Checks that a hint store is whole: schema and attributes, every row's index entry, every done
// image's chunks read in full and consistent with its index entry, and optionally that the store
// holds a given split list row by row. Finds every problem rather than stopping at the first.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace depth_hints {

// How bad a finding is, in increasing order; a verification is as bad as its worst finding.
enum class StoreHealth {
  kWhole,          // nothing found
  kSomeFailed,     // images that generate recorded as failed (their inputs were bad)
  kIncomplete,     // a generate that did not finish: a .partial file or rows still pending
  kSplitMismatch,  // whole, but not made from the given split list
  kDamaged,        // unreadable, truncated, corrupt, or the index disagrees with the data
};

struct StoreFinding {
  StoreHealth health = StoreHealth::kDamaged;
  std::string image;    // the image's split-line text; empty when about the store as a whole
  std::string message;  // one sentence
};

struct StoreVerification {
  std::string path;      // the file checked: the .partial one when only that exists
  bool partial = false;  // the file is the unfinished output of generate (<store>.partial)
  size_t rows = 0, done = 0, failed = 0, pending = 0;  // 0 when the index cannot be read
  std::vector<StoreFinding> findings;                  // in the order found
  std::vector<std::string> notes;                      // worth knowing, not a problem

  StoreHealth health() const;
};

// Called after each row is checked.
using VerifyProgress = std::function<void(size_t rows_checked, size_t rows)>;

// Verifies the store at `path`, or `<path>.partial` when only that exists; a `<path>.journal`
// of an unfinished generate makes it incomplete (only noted beside a finished store).
// `split_path` (empty: none) is a split list the store must hold in the same order and with the
// same SHA-256 (a shard store: its rows of it). Throws StoreError naming the files when none of
// the three exists, and std::runtime_error (ReadSplitList) when the split list cannot be read;
// every problem of the store itself is a finding, its text without the store's path.
StoreVerification VerifyStore(const std::string& path, const std::string& split_path,
                              const VerifyProgress& progress = {});

}  // namespace depth_hints
