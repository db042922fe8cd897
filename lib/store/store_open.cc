#include "store/store_open.h"

#include <fmt/format.h>

#include "store/attribute_digest.h"

namespace depth_hints {
namespace {

// A group that is a hard link of the file itself (a soft or external link could lead anywhere).
hdf5::Handle OpenGroup(hid_t file, const char* name, const std::string& path) {
  H5L_info_t link{};
  if (H5Lget_info(file, name, &link, H5P_DEFAULT) < 0) {
    hdf5::Fail(path, fmt::format("not a hint store: cannot open group /{}", name));
  }
  if (link.type != H5L_TYPE_HARD) {
    throw StoreError(path,
                     fmt::format("not a hint store: /{} is {} link, not a group of the file "
                                 "itself",
                                 name, link.type == H5L_TYPE_SOFT ? "a soft" : "an external"));
  }
  return hdf5::Handle(H5Gopen2(file, name, H5P_DEFAULT), H5Gclose, path,
                      fmt::format("not a hint store: cannot open group /{}", name));
}

// A [N,H,W] hint dataset of `file_type` (int16 or uint8) in chunks of one image; returns N.
size_t CheckHintDataset(const hdf5::Handle& dataset, const char* name, hid_t file_type,
                        const HintCamera& camera, const std::string& path) {
  const std::string what = fmt::format("cannot inspect /{}/{}", store_schema::kHintsGroup, name);
  const hdf5::Handle type(H5Dget_type(dataset.get()), H5Tclose, path, what);
  const std::vector<hsize_t> shape = hdf5::DatasetShape(dataset.get(), path);
  const hsize_t height = camera.height, width = camera.width;
  if (H5Tequal(type.get(), file_type) <= 0 || shape.size() != 3 || shape[1] != height ||
      shape[2] != width) {
    throw StoreError(
        path, fmt::format("not a hint store: /hints/{} must be [N,{},{}] of {} (readers do not "
                          "convert it)",
                          name, height, width, file_type == H5T_STD_I16LE ? "int16" : "uint8"));
  }
  const hdf5::Handle properties(H5Dget_create_plist(dataset.get()), H5Pclose, path, what);
  hsize_t chunk[3] = {0, 0, 0};
  if (H5Pget_layout(properties.get()) != H5D_CHUNKED ||
      H5Pget_chunk(properties.get(), 3, chunk) != 3 || chunk[0] != 1 || chunk[1] != height ||
      chunk[2] != width) {
    throw StoreError(path, fmt::format("not a hint store: /hints/{} is not stored in chunks of one "
                                       "image (1,{},{})",
                                       name, height, width));
  }
  return shape[0];
}

std::optional<ShardPlacement> ReadShardPlacement(hid_t file, const std::string& path) {
  if (!hdf5::HasAttribute(file, shard_attribute::kIndex, path)) return std::nullopt;
  ShardPlacement placement;
  placement.index = hdf5::ReadIntAttribute(file, shard_attribute::kIndex, path);
  placement.count = hdf5::ReadIntAttribute(file, shard_attribute::kCount, path);
  const int32_t first_row = hdf5::ReadIntAttribute(file, shard_attribute::kFirstRow, path);
  const int32_t split_rows = hdf5::ReadIntAttribute(file, shard_attribute::kSplitRows, path);
  if (placement.count < 1 || placement.index < 0 || placement.index >= placement.count ||
      first_row < 0 || split_rows < 0) {
    throw StoreError(
        path, fmt::format(
                  "bad shard store: shard {} of {}, first row {} of {} rows cannot be (negative or "
                  "outside the count)",
                  placement.index, placement.count, first_row, split_rows));
  }
  placement.first_row = static_cast<size_t>(first_row);
  placement.split_rows = static_cast<size_t>(split_rows);
  return placement;
}

}  // namespace

OpenedStore OpenStore(const std::string& path, bool check_digest) {
  hdf5::DisableErrorPrinting();
  OpenedStore store;
  store.file = hdf5::Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, path,
                            "cannot open the hint store");
  const hid_t file = store.file.get();
  store.schema_version = store_schema::ReadSchemaVersion(file, path);
  store.attributes = store_schema::ReadAttributes(file, path);
  store.shard = ReadShardPlacement(file, path);
  const HintCamera& camera = store.attributes.camera;

  const hdf5::Handle hints = OpenGroup(file, store_schema::kHintsGroup, path);
  store.disparity = hdf5::OpenDataset(hints.get(), store_schema::kDisparityDataset, path);
  store.setting = hdf5::OpenDataset(hints.get(), store_schema::kSettingDataset, path);
  const size_t rows = CheckHintDataset(store.disparity, store_schema::kDisparityDataset,
                                       H5T_STD_I16LE, camera, path);
  if (CheckHintDataset(store.setting, store_schema::kSettingDataset, H5T_STD_U8LE, camera, path) !=
      rows) {
    throw StoreError(path, "bad hint store: /hints/disparity and /hints/setting differ in rows");
  }
  const htri_t has_confidence =
      H5Lexists(hints.get(), store_schema::kConfidenceDataset, H5P_DEFAULT);
  if (has_confidence < 0) hdf5::Fail(path, "cannot look for /hints/confidence");
  if (has_confidence > 0) {
    store.confidence = hdf5::OpenDataset(hints.get(), store_schema::kConfidenceDataset, path);
    if (CheckHintDataset(store.confidence, store_schema::kConfidenceDataset, H5T_STD_U8LE, camera,
                         path) != rows) {
      throw StoreError(path,
                       "bad hint store: /hints/disparity and /hints/confidence differ in rows");
    }
  }
  if (!store.attributes.confidence_scale.empty() && has_confidence == 0) {
    throw StoreError(path, "bad hint store: it has a confidence_scale but no /hints/confidence");
  }
  if (rows == 0) {
    throw StoreError(path,
                     "bad hint store: it holds no images (generate never writes an empty store)");
  }
  if (rows > kMaxStoreRows) {
    throw StoreError(path, fmt::format("bad hint store: /hints/disparity declares {} entries, more "
                                       "than the {} rows a store may have",
                                       rows, kMaxStoreRows));
  }
  store.rows = rows;
  const hdf5::Handle index = OpenGroup(file, store_schema::kIndexGroup, path);
  store.index = store_schema::OpenIndex(index.get(), rows, path);
  store.index.sealed = store.schema_version >= 4;
  if (check_digest) CheckAttributesDigest(file, store.schema_version >= 4, path);
  return store;
}

}  // namespace depth_hints
