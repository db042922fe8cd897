// `merge`: joins the shard stores of one sharded generate run into one ordinary hint store with
// the rows of the whole split list, in split order. Compressed chunks are copied as they are
// (H5Dread_chunk -> H5Dwrite_chunk, nothing decoded) unless another codec or a deflate level is
// asked for, or a shard stores its chunks otherwise than the output (another chunk shape or
// filter pipeline, as after h5repack): then its images are decoded and encoded again. The result
// is self-contained and equals, image by image, the store of a single-process run of the same
// split (with that codec and level). Shards are opened one at a time.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/hint_store.h"
#include "store/store_codec.h"

namespace depth_hints {

// How the merged store is compressed. Unset: as the shards are, their chunks copied. Set: every
// done image is decoded and encoded again (EncodeHint) with this codec and deflate level.
struct MergeCoding {
  std::optional<StoreCodec> codec;
  std::optional<int> deflate_level;  // 0..9; with a codec alone, the default level
};

struct MergeSummary {
  size_t shards = 0, rows = 0, done = 0, failed = 0;
  uint64_t store_bytes = 0;
  bool reencoded = false;  // chunks were encoded again (MergeCoding, or a shard stored otherwise)
};

// Refuses, with a StoreError naming the shard file and the problem, unless `shard_paths` are
// exactly shards 0..N-1 of one run: each a readable shard store, all with the same attributes
// (split checksum included), rows contiguous and covering the split, no row pending. Writes
// <out_path>.partial and renames it to `out_path` once complete. A codec this HDF5 cannot write
// is refused before anything is written, and so is (OutputError) an existing `out_path` that is
// not a store with the merged attributes (unless `overwrite`), a shard, or a symbolic link.
MergeSummary MergeShardStores(const std::vector<std::string>& shard_paths,
                              const std::string& out_path, const MergeCoding& coding = {},
                              bool overwrite = false);

}  // namespace depth_hints
