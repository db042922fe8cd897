#include "store/store_merge.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "store/hdf5_util.h"
#include "store/hint_encoding.h"
#include "store/hint_store_reader.h"
#include "store/hint_store_writer.h"
#include "store/store_identity.h"
#include "store/store_open.h"
#include "store/store_schema.h"
#include "store/store_shard.h"
#include "util/output_file.h"

namespace depth_hints {
namespace {

// What a shard store says about itself and its rows (read and closed again: merge opens one
// shard at a time).
struct Shard {
  std::string path;
  StoreAttributes attributes;
  ShardPlacement placement;
  std::vector<ImageRecord> records;

  std::string Name() const {
    return fmt::format("shard {}/{} ({})", placement.index, placement.count, path);
  }
};

OpenedStore OpenShardStore(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw StoreError(path, "no such shard store");
  OpenedStore store = OpenStore(path);
  if (!store.shard) {
    throw StoreError(
        path,
        fmt::format("not a shard store (no '{}' attribute): it was not made with generate --shard",
                    shard_attribute::kIndex));
  }
  return store;
}

Shard ReadShard(const std::string& path) {
  OpenedStore store = OpenShardStore(path);
  Shard shard{path, store.attributes, *store.shard,
              store_schema::ReadIndex(store.index, store.rows, path)};
  const auto pending =
      std::find_if(shard.records.begin(), shard.records.end(),
                   [](const ImageRecord& r) { return r.status == ImageStatus::kPending; });
  if (pending != shard.records.end()) {
    throw StoreError(fmt::format(
        "{} is incomplete: {} of its {} rows are pending, the first {}", shard.Name(),
        std::count_if(pending, shard.records.end(),
                      [](const ImageRecord& r) { return r.status == ImageStatus::kPending; }),
        shard.records.size(), ToString(pending->id)));
  }
  return shard;
}

// Checks that `shards` (sorted by index) are all of one run and tile its split list.
void CheckShardsFormOneRun(const std::vector<Shard>& shards) {
  const Shard& first = shards.front();
  const int count = first.placement.count;
  size_t next_row = 0;
  for (size_t k = 0; k < shards.size(); ++k) {
    const Shard& shard = shards[k];
    const ShardPlacement& placement = shard.placement;
    if (placement.count != count || placement.split_rows != first.placement.split_rows) {
      throw StoreError(
          fmt::format("{} is not of the same run as {}: it is one of {} shards of {} "
                      "rows, not one of {} of {} rows",
                      shard.Name(), first.Name(), placement.count, placement.split_rows, count,
                      first.placement.split_rows));
    }
    if (k > 0 && placement.index == shards[k - 1].placement.index) {
      throw StoreError(fmt::format("shard {}/{} is given twice: {} and {}", placement.index, count,
                                   shards[k - 1].path, shard.path));
    }
    const std::string difference =
        AttributeDifference(shard.attributes, shard.Name(), first.attributes, first.Name());
    if (!difference.empty()) {
      throw StoreError(fmt::format("{} is not of the same run as {}: {}", shard.Name(),
                                   first.Name(), difference));
    }
  }
  std::vector<bool> present(count, false);
  for (const Shard& shard : shards) {
    if (shard.placement.index < 0 || shard.placement.index >= count) {
      throw StoreError(shard.path, fmt::format("shard index {} is not below the count {}",
                                               shard.placement.index, count));
    }
    present[shard.placement.index] = true;
  }
  for (int index = 0; index < count; ++index) {
    if (!present[index]) {
      throw StoreError(fmt::format("shard {}/{} is missing: the inputs hold {} of the {} shards",
                                   index, count, shards.size(), count));
    }
  }
  for (const Shard& shard : shards) {
    if (shard.placement.first_row != next_row) {
      throw StoreError(fmt::format("{} starts at split row {}, but the shards before it end at {}",
                                   shard.Name(), shard.placement.first_row, next_row));
    }
    next_row += shard.records.size();
  }
  if (next_row != first.placement.split_rows) {
    throw StoreError(fmt::format("the {} shards hold {} rows, but their split list has {}", count,
                                 next_row, first.placement.split_rows));
  }
}

// The stored (filtered) chunk of image `row` of a [N,H,W] dataset.
std::vector<uint8_t> ReadRawChunk(const hdf5::Handle& dataset, size_t row,
                                  const std::string& path) {
  const std::string what = fmt::format("cannot read the stored chunk of row {}", row);
  const hsize_t offset[3] = {row, 0, 0};
  hsize_t bytes = 0;
  hdf5::Check(H5Dget_chunk_storage_size(dataset.get(), offset, &bytes), path, what);
  if (bytes == 0) throw StoreError(path, fmt::format("row {} is done but has no chunk", row));
  std::vector<uint8_t> chunk(bytes);
  uint32_t filter_mask = 0;
  hdf5::Check(H5Dread_chunk(dataset.get(), H5P_DEFAULT, offset, &filter_mask, chunk.data()), path,
              what);
  if (filter_mask != 0) {
    throw StoreError(path, fmt::format("row {} was stored with a filter skipped", row));
  }
  return chunk;
}

// The stored chunks of done image `local` of `shard`, as they are.
EncodedHint CopiedChunks(const OpenedStore& shard, size_t local, cv::Size size,
                         const std::string& path) {
  EncodedHint hint{size,
                   ReadRawChunk(shard.disparity, local, path),
                   ReadRawChunk(shard.setting, local, path),
                   {}};
  if (shard.confidence.get() != H5I_INVALID_HID) {
    hint.confidence_chunk = ReadRawChunk(shard.confidence, local, path);
  }
  return hint;
}

// Whether the chunks of `shard` are stored exactly as `writer` stores its own.
bool StoredAlike(const OpenedStore& shard, const HintStoreWriter& writer, const std::string& path) {
  const std::array<std::string, 3> layouts = writer.HintLayouts();
  const hid_t datasets[3] = {shard.disparity.get(), shard.setting.get(), shard.confidence.get()};
  for (size_t k = 0; k < layouts.size(); ++k) {
    const bool present = datasets[k] != H5I_INVALID_HID;
    if (present != !layouts[k].empty()) return false;
    if (present && hdf5::ChunkLayout(datasets[k], path) != layouts[k]) return false;
  }
  return true;
}

}  // namespace

MergeSummary MergeShardStores(const std::vector<std::string>& shard_paths,
                              const std::string& out_path, const MergeCoding& coding,
                              bool overwrite) {
  hdf5::DisableErrorPrinting();
  if (shard_paths.empty()) throw StoreError(out_path, "no shard stores to merge");
  FileSet inputs;
  for (const std::string& path : shard_paths) {
    inputs.Add(path, fmt::format("the shard store {} it merges", path));
  }
  OutputRule partial_rule;  // merge's own temporary: replaced, unless an input or a link
  partial_rule.overwrite = true;
  partial_rule.inputs = &inputs;
  CheckOutputTarget(out_path + ".partial", partial_rule);
  std::vector<Shard> shards;
  for (const std::string& path : shard_paths) shards.push_back(ReadShard(path));
  std::sort(shards.begin(), shards.end(),
            [](const Shard& a, const Shard& b) { return a.placement.index < b.placement.index; });
  CheckShardsFormOneRun(shards);

  std::vector<ImageRecord> rows;
  for (const Shard& shard : shards) {
    rows.insert(rows.end(), shard.records.begin(), shard.records.end());
  }
  StoreAttributes attributes = shards.front().attributes;
  const bool reencode = coding.deflate_level.has_value() ||
                        (coding.codec.has_value() && *coding.codec != attributes.codec);
  if (coding.codec) attributes.codec = *coding.codec;
  const int deflate_level = coding.deflate_level.value_or(kDefaultDeflateLevel);
  if (deflate_level < 0 || deflate_level > 9) {
    throw StoreError(out_path, fmt::format("deflate level must be 0..9, got {}", deflate_level));
  }
  // An existing --out is this job's when it is a store with the merged store's attributes.
  OutputRule rule;
  rule.job = JobIdentity("merge", out_path);
  rule.overwrite = overwrite;
  rule.inputs = &inputs;
  rule.made_for_job = [&attributes](const std::string& path) {
    try {
      return AttributeDifference(HintStoreReader(path).attributes(), path, attributes,
                                 "the merged shards")
          .empty();
    } catch (const StoreError&) {
      return false;
    }
  };
  CheckOutputTarget(out_path, rule);
  const std::string partial_path = out_path + ".partial";
  MergeSummary summary;
  summary.shards = shards.size();
  summary.rows = rows.size();
  summary.reencoded = reencode;
  try {
    HintStoreWriter writer(partial_path, attributes, rows);
    const cv::Size size(attributes.camera.width, attributes.camera.height);
    size_t row = 0;
    for (const Shard& shard : shards) {
      // Opened again, one at a time; a shard stored otherwise than the output (h5repack) is
      // decoded and encoded again rather than copied.
      std::optional<OpenedStore> stored(OpenShardStore(shard.path));
      const bool decode = reencode || !StoredAlike(*stored, writer, shard.path);
      if (decode) stored.reset();
      const std::unique_ptr<HintStoreReader> decoder =
          decode ? std::make_unique<HintStoreReader>(shard.path) : nullptr;
      summary.reencoded = summary.reencoded || decode;
      for (size_t local = 0; local < shard.records.size(); ++local, ++row) {
        const ImageRecord& record = shard.records[local];
        if (record.status == ImageStatus::kDone) {
          writer.WriteHint(
              row,
              decode ? EncodeHint(decoder->ReadHint(local), deflate_level, attributes.codec)
                     : CopiedChunks(*stored, local, size, shard.path),
              record);
          ++summary.done;
        } else {
          writer.WriteFailure(row, record);
          ++summary.failed;
        }
      }
    }
    writer.Close();
    PublishFile(partial_path, out_path);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(partial_path, ignored);
    throw;
  }
  std::error_code error;
  summary.store_bytes = std::filesystem::file_size(out_path, error);
  return summary;
}

}  // namespace depth_hints
