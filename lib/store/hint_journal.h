// The crash-safe record of a generate run in progress: an append-only file of finished images
// (index entry + encoded hint chunks), each entry closed by a CRC-32. A kill or a full disk in
// the middle of an append leaves a torn last entry, which reopening drops, so every entry read
// back was written whole; an entry damaged later is skipped alone. HDF5 is not involved: a killed
// HDF5 1.10 writer can leave a file that no longer opens, while this file only ever grows by whole,
// checked entries.
// A HintJournal is not thread-safe: one thread writes it (generate's writing stage).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "store/hint_encoding.h"
#include "store/hint_store.h"

namespace depth_hints {

// A journaled (done) image: its row, what its index entry needs, where its chunks are.
struct JournalEntry {
  size_t row = 0;
  std::string image;  // its split-list text, to check that the row still holds it
  int source_width = 0, source_height = 0;
  float coverage = 0.f;
  cv::Size hint_size;
  uint64_t chunks_offset = 0;  // disparity chunk, then setting chunk, then confidence chunk
  uint32_t disparity_bytes = 0, setting_bytes = 0, confidence_bytes = 0;  // 0: no confidence
};

class HintJournal {
 public:
  // Opens `path` for `job` (text naming everything its entries depend on) and takes an exclusive
  // lock on it before anything else: the file is created with O_EXCL when missing, and a second
  // run finds it locked (StoreError saying so) and changes nothing. An existing journal must have
  // been created for the same `job` (else StoreError naming the path); its whole entries are
  // loaded, a torn tail is cut off, and a damaged entry costs only itself (dropped(), the
  // entries after it are kept). `start_over`: its entries, of whatever job, are discarded once it
  // is locked. Throws StoreError naming the path on I/O errors.
  HintJournal(const std::string& path, const std::string& job, bool start_over = false);
  ~HintJournal();
  HintJournal(const HintJournal&) = delete;
  HintJournal& operator=(const HintJournal&) = delete;

  // The whole entries of the journal at `path`, read without changing or locking it (a run may
  // be appending to it); none while it is empty (just created). StoreError when it is not a
  // journal.
  static std::vector<JournalEntry> ReadEntries(const std::string& path);

  const std::string& path() const { return path_; }
  // Whether this open made the journal (none was there, or start_over): it holds no entry of an
  // earlier run.
  bool created() const { return created_; }
  // Damaged entries skipped when it was opened (entries after them were kept).
  size_t dropped() const { return dropped_; }
  // Removes the journal's file; the lock is held until this object is destroyed, so a run
  // waiting for it never takes over a removed file.
  void Remove();
  // The entries found when the journal was opened, in file order (appended ones not included).
  const std::vector<JournalEntry>& loaded() const { return loaded_; }

  // Appends a done image. On an I/O error (a full disk) the partial entry is cut off again and
  // StoreError names the path and the system's reason; the journal stays usable for resuming.
  void Append(size_t row, const std::string& image, const ImageRecord& record,
              const EncodedHint& hint);
  // The chunks of an entry (loaded or appended).
  EncodedHint ReadHint(const JournalEntry& entry) const;
  // All entries: the loaded ones, then those appended since, in file order.
  const std::vector<JournalEntry>& entries() const { return entries_; }
  // Makes everything appended so far durable (fdatasync); throws StoreError on failure.
  void Sync();

 private:
  std::string path_;
  int fd_ = -1;
  uint64_t end_ = 0;  // file offset after the last whole entry
  bool created_ = false;
  size_t dropped_ = 0;
  std::vector<JournalEntry> loaded_, entries_;
};

}  // namespace depth_hints
