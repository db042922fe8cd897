// Internal to the store: the schema documented in hint_store.h, written and read in one place
// so that the writer and the reader cannot disagree on a name or a type.
#pragma once

#include <string>
#include <vector>

#include "store/hdf5_util.h"
#include "store/hint_store.h"

namespace depth_hints::store_schema {

constexpr char kHintsGroup[] = "hints";
constexpr char kIndexGroup[] = "index";
constexpr char kDisparityDataset[] = "disparity";
constexpr char kSettingDataset[] = "setting";
constexpr char kConfidenceDataset[] = "confidence";  // optional (schema 3)
constexpr int16_t kHoleDisparity = 0;

// Writes all root attributes, including schema_version and created_utc (now).
void WriteAttributes(hid_t file, const StoreAttributes& attributes, const std::string& path);
// The schema_version; throws StoreError when it is missing or not
// kOldestReadableSchemaVersion..kStoreSchemaVersion.
int32_t ReadSchemaVersion(hid_t file, const std::string& path);
// Reads the root attributes; throws StoreError when the file is not a hint store, for a schema
// version as above, and for a camera that is not HintCamera::Reference of the hint size (within
// float rounding) or a size beyond WithinImageLimits. The digest is not checked here (OpenStore).
StoreAttributes ReadAttributes(hid_t file, const std::string& path);

// The open datasets of /index, one per ImageRecord field; the calibration columns (fx,
// baseline, doffs) are not open for a schema 1 store, which has none.
struct IndexDatasets {
  hdf5::Handle sequence, frame, side, source_width, source_height, coverage, status, error;
  hdf5::Handle fx, baseline, doffs;
  hdf5::Handle image_path;  // not open for stores before schema 3
  bool sealed = false;      // schema 4 and later: the id texts must have their digest
};

// The attribute of /index/sequence that seals the id texts (schema 4): the hex SHA-256 of every
// stored sequence, then every image_path (none before schema 3), each followed by a NUL byte.
// Variable-length strings live outside the datasets' chunks, which Fletcher-32 covers.
constexpr char kIndexTextDigest[] = "text_sha256";

IndexDatasets CreateIndex(hid_t index_group, size_t rows, const std::string& path);
// Opens /index; throws StoreError unless every dataset holds `rows` entries of exactly the type
// the schema gives it.
IndexDatasets OpenIndex(hid_t index_group, size_t rows, const std::string& path);
// Writes the calibration of records[0..count) to rows [first, first + count).
void WriteIndexCalibration(const IndexDatasets& index, size_t first, const ImageRecord* records,
                           size_t count, const std::string& path);
// Writes the ids (sequence, frame, side) and image paths of records[0..count) to rows
// [first, first + count).
void WriteIndexIds(const IndexDatasets& index, size_t first, const ImageRecord* records,
                   size_t count, const std::string& path);
// Writes what became of records[0..count) (source size, coverage, status, and the error when
// `with_error`) to rows [first, first + count). Without the error, nothing goes to HDF5's global
// heap, which keeps per-image updates cheap.
void WriteIndexOutcomes(const IndexDatasets& index, size_t first, const ImageRecord* records,
                        size_t count, bool with_error, const std::string& path);
// The attribute of /index/sequence that seals where the strings are (schema 4): the hex SHA-256
// of the bytes /index/sequence, error and image_path keep in the file, their references to the
// strings, which HDF5 follows unchecked (a damaged one can crash it).
constexpr char kIndexStorageDigest[] = "text_storage_sha256";
// Flushes `file` and writes kIndexStorageDigest; call when no index string changes any more.
void SealIndexStorage(hid_t file, const IndexDatasets& index, const std::string& path);
// Throws StoreError "damaged store: ..." unless the stored references match kIndexStorageDigest
// (when it is missing: only if `index.sealed`); call before any string of the index is read.
void CheckIndexStorage(const IndexDatasets& index, const std::string& path);
// Writes kIndexTextDigest over the id texts as stored now; call once they are written.
void SealIndexText(const IndexDatasets& index, const std::string& path);
// Throws StoreError "damaged store: ..." unless the id texts read (`image_path` empty for a store
// without the column) match kIndexTextDigest; when it is missing, only if `index.sealed`.
void CheckIndexText(const IndexDatasets& index, const std::vector<std::string>& sequence,
                    const std::vector<std::string>& image_path, const std::string& path);
// Reads every row, checking the string references (CheckIndexStorage), the id texts
// (CheckIndexText) and each calibration.
std::vector<ImageRecord> ReadIndex(const IndexDatasets& index, size_t rows,
                                   const std::string& path);

}  // namespace depth_hints::store_schema
