// Creates a hint store and fills its rows. Not thread-safe: call from one thread (libhdf5 is
// not thread-safe); encode hints elsewhere with EncodeHint.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "store/hint_encoding.h"
#include "store/hint_store.h"
#include "store/store_shard.h"

namespace depth_hints {

// Empty when the HDF5 library in use can write and read stores of `codec`; else one sentence
// saying why not.
std::string StoreCodecUnavailable(StoreCodec codec);

class HintStoreWriter {
 public:
  // Creates (truncating) the file at `path` with one pending row per entry of `rows` (their
  // ids and calibration are stored, their status and error not); a shard store also records its
  // `shard` placement; the datasets are filtered as attributes.codec says. Throws StoreError
  // naming the path and the HDF5/system reason when it cannot be created, for no rows or an
  // empty camera size, and for a codec this HDF5 cannot write (StoreCodecUnavailable).
  HintStoreWriter(const std::string& path, const StoreAttributes& attributes,
                  const std::vector<ImageRecord>& rows,
                  const std::optional<ShardPlacement>& shard = std::nullopt);
  ~HintStoreWriter();
  HintStoreWriter(const HintStoreWriter&) = delete;
  HintStoreWriter& operator=(const HintStoreWriter&) = delete;

  // Stores the hint chunks of `row`, then its index entry (`record` with status kDone and no
  // error). Throws StoreError for a row out of range, a record whose id is not the row's, a hint
  // of another size than the store's, or I/O errors.
  void WriteHint(size_t row, const EncodedHint& hint, const ImageRecord& record);
  // Stores the index entry of a row that has no hint (`record` with status kFailed). Throws
  // StoreError as WriteHint does.
  void WriteFailure(size_t row, const ImageRecord& record);
  // How /hints/disparity, setting and confidence store a chunk (hdf5::ChunkLayout; confidence
  // empty without one): a chunk copied from a dataset of the same layout needs no re-encoding.
  std::array<std::string, 3> HintLayouts() const;
  // Pushes everything written so far to the file.
  void Flush();
  // Flushes and closes; throws StoreError on failure. The destructor closes silently.
  void Close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace depth_hints
