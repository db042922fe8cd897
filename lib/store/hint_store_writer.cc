#include "store/hint_store_writer.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <initializer_list>
#include <utility>

#include "store/attribute_digest.h"
#include "store/hdf5_util.h"
#include "store/store_attributes.h"
#include "store/store_schema.h"

namespace depth_hints {
namespace {

// Checks that HDF5 gave the SZIP filter of `dataset` the parameters EncodeHint uses.
void CheckSzipParameters(hid_t dataset, const HintCamera& camera, int bits, const std::string& path,
                         const std::string& what) {
  const hdf5::Handle properties(H5Dget_create_plist(dataset), H5Pclose, path, what);
  unsigned flags = 0;
  size_t count = 4;
  std::array<unsigned, 4> given{};
  hdf5::Check(H5Pget_filter_by_id2(properties.get(), H5Z_FILTER_SZIP, &flags, &count, given.data(),
                                   0, nullptr, nullptr),
              path, what);
  const std::array<unsigned, 4> expected = SzipParameters(camera.width, camera.height, bits);
  if (count != 4 || given != expected) {
    throw StoreError(
        path,
        fmt::format("{}: this HDF5 library gives SZIP the parameters {}, the encoder uses {}", what,
                    fmt::join(given.begin(), given.begin() + std::min<size_t>(count, 4), " "),
                    fmt::join(expected, " ")));
  }
}

// A [rows, H, W] dataset in chunks of one image, shuffled then deflated (with `szip`, SZIP then
// Fletcher-32 instead), allocated chunk by chunk as images are written; unwritten images read as
// `fill`.
template <typename T>
hdf5::Handle CreateHintDataset(hid_t group, const char* name, T fill, size_t rows,
                               const HintCamera& camera, const std::string& path,
                               bool szip = false) {
  const hsize_t dims[3] = {rows, static_cast<hsize_t>(camera.height),
                           static_cast<hsize_t>(camera.width)};
  const hsize_t chunk[3] = {1, dims[1], dims[2]};
  const std::string what =
      fmt::format("cannot create dataset /{}/{}", store_schema::kHintsGroup, name);
  const hdf5::Handle space(H5Screate_simple(3, dims, nullptr), H5Sclose, path, what);
  const hdf5::Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, path, what);
  hdf5::Check(H5Pset_chunk(properties.get(), 3, chunk), path, what);
  if (szip) {
    hdf5::Check(H5Pset_szip(properties.get(), H5_SZIP_NN_OPTION_MASK, kSzipPixelsPerBlock), path,
                what);
    hdf5::Check(H5Pset_fletcher32(properties.get()), path, what);
  } else {
    hdf5::Check(H5Pset_shuffle(properties.get()), path, what);
    hdf5::Check(H5Pset_deflate(properties.get(), kDefaultDeflateLevel), path, what);
  }
  hdf5::Check(H5Pset_fill_value(properties.get(), hdf5::TypeOf<T>::Memory(), &fill), path, what);
  hdf5::Check(H5Pset_alloc_time(properties.get(), H5D_ALLOC_TIME_INCR), path, what);
  hdf5::Handle dataset(H5Dcreate2(group, name, hdf5::TypeOf<T>::File(), space.get(), H5P_DEFAULT,
                                  properties.get(), H5P_DEFAULT),
                       H5Dclose, path, what);
  if (szip) CheckSzipParameters(dataset.get(), camera, 8 * sizeof(T), path, what);
  return dataset;
}

}  // namespace

std::string StoreCodecUnavailable(StoreCodec codec) {
  if (codec != StoreCodec::kSzip) return "";
  unsigned config = 0;
  if (H5Zfilter_avail(H5Z_FILTER_SZIP) <= 0 || H5Zget_filter_info(H5Z_FILTER_SZIP, &config) < 0 ||
      !(config & H5Z_FILTER_CONFIG_ENCODE_ENABLED) ||
      !(config & H5Z_FILTER_CONFIG_DECODE_ENABLED)) {
    H5Eclear2(H5E_DEFAULT);
    unsigned major = 0, minor = 0, release = 0;
    H5get_libversion(&major, &minor, &release);
    return fmt::format(
        "--codec szip: the HDF5 library in use ({}.{}.{}) cannot encode and decode SZIP (it was "
        "built without libaec or szip); use --codec deflate",
        major, minor, release);
  }
  return "";
}

struct HintStoreWriter::Impl {
  std::string path;
  HintCamera camera;
  std::vector<ImageId> ids;                     // of the rows, fixed when the store is created
  std::vector<bool> has_error;                  // whether the stored error of a row is not empty
  hdf5::Handle file;                            // declared before the datasets: closed after them
  hdf5::Handle disparity, setting, confidence;  // confidence: only with a confidence_scale
  store_schema::IndexDatasets index;

  void CheckRow(size_t row, const ImageId& id) const {
    if (row >= ids.size()) {
      throw StoreError(
          path, fmt::format("row {} is out of range (the store has {} rows)", row, ids.size()));
    }
    if (!(ids[row] == id)) {
      throw StoreError(path, fmt::format("row {} holds image {}, not {}", row, ToString(ids[row]),
                                         ToString(id)));
    }
  }

  void WriteChunk(const hdf5::Handle& dataset, size_t row,
                  const std::vector<uint8_t>& chunk) const {
    const hsize_t offset[3] = {row, 0, 0};
    hdf5::Check(H5Dwrite_chunk(dataset.get(), H5P_DEFAULT, 0, offset, chunk.size(), chunk.data()),
                path, fmt::format("cannot write the hint of row {} ({})", row, ToString(ids[row])));
  }

  // The error goes to the file only when it is or was not empty (see WriteIndexOutcomes).
  void WriteOutcome(size_t row, const ImageRecord& record) {
    const bool with_error = has_error[row] || !record.error.empty();
    store_schema::WriteIndexOutcomes(index, row, &record, 1, with_error, path);
    has_error[row] = !record.error.empty();
  }
};

HintStoreWriter::HintStoreWriter(const std::string& path, const StoreAttributes& attributes,
                                 const std::vector<ImageRecord>& rows,
                                 const std::optional<ShardPlacement>& shard)
    : impl_(std::make_unique<Impl>()) {
  hdf5::DisableErrorPrinting();
  if (const std::string unavailable = StoreCodecUnavailable(attributes.codec);
      !unavailable.empty()) {
    throw StoreError(path, unavailable);
  }
  if (rows.empty() || rows.size() > kMaxStoreRows || attributes.camera.width <= 0 ||
      attributes.camera.height <= 0) {
    throw StoreError(
        path,
        fmt::format("cannot create a hint store of {} rows of {}x{} hints: it needs rows and "
                    "a size (and at most {} rows)",
                    rows.size(), attributes.camera.width, attributes.camera.height, kMaxStoreRows));
  }
  Impl& impl = *impl_;
  impl.path = path;
  impl.camera = attributes.camera;
  for (const ImageRecord& record : rows) impl.ids.push_back(record.id);
  impl.has_error.assign(rows.size(), false);
  impl.file = hdf5::Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                           H5Fclose, path, "cannot create the hint store");
  store_schema::WriteAttributes(impl.file.get(), attributes, path);
  if (shard) {
    for (const auto& [name, value] :
         {std::pair{shard_attribute::kIndex, shard->index},
          std::pair{shard_attribute::kCount, shard->count},
          std::pair{shard_attribute::kFirstRow, static_cast<int>(shard->first_row)},
          std::pair{shard_attribute::kSplitRows, static_cast<int>(shard->split_rows)}}) {
      hdf5::WriteAttribute(impl.file.get(), name, int32_t{value}, path);
    }
  }
  WriteAttributesDigest(impl.file.get(), path);  // after the last root attribute

  const hdf5::Handle hints(
      H5Gcreate2(impl.file.get(), store_schema::kHintsGroup, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Gclose, path, "cannot create group /hints");
  impl.disparity =
      CreateHintDataset(hints.get(), store_schema::kDisparityDataset, store_schema::kHoleDisparity,
                        rows.size(), impl.camera, path, attributes.codec == StoreCodec::kSzip);
  impl.setting = CreateHintDataset(hints.get(), store_schema::kSettingDataset, kHoleSetting,
                                   rows.size(), impl.camera, path);
  if (!attributes.confidence_scale.empty()) {
    impl.confidence = CreateHintDataset(hints.get(), store_schema::kConfidenceDataset, uint8_t{0},
                                        rows.size(), impl.camera, path);
  }

  const hdf5::Handle index(
      H5Gcreate2(impl.file.get(), store_schema::kIndexGroup, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Gclose, path, "cannot create group /index");
  impl.index = store_schema::CreateIndex(index.get(), rows.size(), path);
  std::vector<ImageRecord> pending = rows;
  for (ImageRecord& record : pending) {
    record.status = ImageStatus::kPending;
    record.error.clear();
  }
  store_schema::WriteIndexIds(impl.index, 0, pending.data(), pending.size(), path);
  store_schema::SealIndexText(impl.index, path);
  store_schema::WriteIndexCalibration(impl.index, 0, pending.data(), pending.size(), path);
  store_schema::WriteIndexOutcomes(impl.index, 0, pending.data(), pending.size(), true, path);
}

HintStoreWriter::~HintStoreWriter() = default;

void HintStoreWriter::WriteHint(size_t row, const EncodedHint& hint, const ImageRecord& record) {
  Impl& impl = *impl_;
  impl.CheckRow(row, record.id);
  const cv::Size store_size(impl.camera.width, impl.camera.height);
  if (hint.size != store_size || hint.disparity_chunk.empty() || hint.setting_chunk.empty()) {
    throw StoreError(impl.path,
                     fmt::format("the hint of row {} ({}) is {}x{} with {}+{} chunk bytes; the "
                                 "store holds {}x{} hints",
                                 row, ToString(record.id), hint.size.width, hint.size.height,
                                 hint.disparity_chunk.size(), hint.setting_chunk.size(),
                                 store_size.width, store_size.height));
  }
  const bool store_has_confidence = impl.confidence.get() != H5I_INVALID_HID;
  if (store_has_confidence == hint.confidence_chunk.empty()) {
    throw StoreError(
        impl.path,
        fmt::format("the hint of row {} ({}) {}, but the store {}", row, ToString(record.id),
                    hint.confidence_chunk.empty() ? "has no confidence" : "has a confidence",
                    store_has_confidence ? "keeps one" : "keeps none"));
  }
  impl.WriteChunk(impl.disparity, row, hint.disparity_chunk);
  impl.WriteChunk(impl.setting, row, hint.setting_chunk);
  if (store_has_confidence) impl.WriteChunk(impl.confidence, row, hint.confidence_chunk);
  ImageRecord done = record;
  done.status = ImageStatus::kDone;
  done.error.clear();
  impl.WriteOutcome(row, done);
}

void HintStoreWriter::WriteFailure(size_t row, const ImageRecord& record) {
  impl_->CheckRow(row, record.id);
  ImageRecord failed = record;
  failed.status = ImageStatus::kFailed;
  impl_->WriteOutcome(row, failed);
}

std::array<std::string, 3> HintStoreWriter::HintLayouts() const {
  const Impl& impl = *impl_;
  return {hdf5::ChunkLayout(impl.disparity.get(), impl.path),
          hdf5::ChunkLayout(impl.setting.get(), impl.path),
          impl.confidence.get() == H5I_INVALID_HID
              ? std::string()
              : hdf5::ChunkLayout(impl.confidence.get(), impl.path)};
}

void HintStoreWriter::Flush() {
  hdf5::Check(H5Fflush(impl_->file.get(), H5F_SCOPE_LOCAL), impl_->path,
              "cannot flush the hint store");
}

void HintStoreWriter::Close() {
  Impl& impl = *impl_;
  store_schema::IndexDatasets& index = impl.index;
  store_schema::SealIndexStorage(impl.file.get(), index, impl.path);
  if (impl.confidence.get() != H5I_INVALID_HID) {
    hdf5::Check(impl.confidence.Close(), impl.path, "cannot close a dataset of the hint store");
  }
  for (hdf5::Handle* dataset :
       {&impl.disparity, &impl.setting, &index.sequence, &index.frame, &index.side,
        &index.source_width, &index.source_height, &index.coverage, &index.status, &index.error,
        &index.fx, &index.baseline, &index.doffs, &index.image_path}) {
    hdf5::Check(dataset->Close(), impl.path, "cannot close a dataset of the hint store");
  }
  hdf5::Check(impl.file.Close(), impl.path, "cannot close the hint store");
}

}  // namespace depth_hints
