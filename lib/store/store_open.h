// Internal to the store: the checks every reader runs when it opens a store, in one place
// (HintStoreReader, merge and verify open stores only through OpenStore).
#pragma once

#include <optional>
#include <string>

#include "store/hdf5_util.h"
#include "store/hint_store.h"
#include "store/store_attributes.h"
#include "store/store_schema.h"
#include "store/store_shard.h"

namespace depth_hints {

// An open store that passed the checks; its index columns open, not read.
struct OpenedStore {
  hdf5::Handle file;  // declared first: closed last
  int schema_version = 0;
  StoreAttributes attributes;
  std::optional<ShardPlacement> shard;          // the placement of a shard store
  hdf5::Handle disparity, setting, confidence;  // confidence: invalid when the store has none
  size_t rows = 0;
  store_schema::IndexDatasets index;
};

// Opens `path` read-only and checks, throwing StoreError naming it and the first problem: the
// attributes (ReadAttributes; a shard placement inside its count), /hints and /index and every
// dataset in them hard links of this file holding their own data, the hint datasets of exactly
// the schema's types, [N,H,W] in chunks of (1,H,W), 1 <= N <= kMaxStoreRows, every index column
// N entries of its type (before anything is allocated for them), and, last, the digest of the
// root attributes (CheckAttributesDigest, required from schema 4) unless `check_digest` is false
// (verify, which reports it among its other findings).
OpenedStore OpenStore(const std::string& path, bool check_digest = true);

}  // namespace depth_hints
